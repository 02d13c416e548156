// The shared-module loader: finds a module in the first directory that has it, returns its
// symbol, and names every path tried (and why each failed) when it cannot.
#include <gtest/gtest.h>

#include <filesystem>

#include "concord/core/shared_module.h"

namespace concord {
namespace {

constexpr const char* kModule = "libconcord_test_module.so";

TEST(SharedModule, LoadsTheSymbolFromTheFirstDirectoryThatHasTheModule) {
  const Result<void*> symbol = load_module_symbol(
      kModule, "concord_test_module_answer", {"/nonexistent/modules", CONCORD_TEST_MODULE_DIR});
  ASSERT_TRUE(symbol.ok()) << symbol.status().message();
  using Answer = int (*)();
  EXPECT_EQ(reinterpret_cast<Answer>(*symbol)(), 42);
}

TEST(SharedModule, ErrorsNameEveryPathTriedAndWhy) {
  Result<void*> r = load_module_symbol(kModule, "no_such_symbol",
                                       {"/nonexistent/modules", CONCORD_TEST_MODULE_DIR});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kIoError);
  const std::string& message = r.status().message();
  EXPECT_NE(message.find("cannot load libconcord_test_module.so"), std::string::npos) << message;
  EXPECT_NE(message.find("/nonexistent/modules/libconcord_test_module.so"), std::string::npos)
      << message;
  EXPECT_NE(message.find(std::string(CONCORD_TEST_MODULE_DIR) + "/" + kModule +
                         ": no symbol no_such_symbol"),
            std::string::npos)
      << message;

  r = load_module_symbol(kModule, "concord_test_module_answer", {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("no directories"), std::string::npos);
}

TEST(SharedModule, ExecutableDirectoriesStartWithTheExecutablesOwn) {
  const std::vector<std::string> dirs = executable_module_directories("../lib/concord");
  ASSERT_EQ(dirs.size(), 2u);
  EXPECT_FALSE(dirs[0].empty());
  EXPECT_EQ(dirs[1], (std::filesystem::path(dirs[0]).parent_path() / "lib/concord").string());
}

}  // namespace
}  // namespace concord
