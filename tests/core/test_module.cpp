// A shared module for test_shared_module.cpp: one C symbol with a known value.
extern "C" int concord_test_module_answer() { return 42; }
