# Fails unless README.md contains readme_example.cpp verbatim (inside its ```cpp block).
file(READ "${README}" readme)
file(READ "${EXAMPLE}" example)
string(FIND "${readme}" "${example}" position)
if(position EQUAL -1)
  message(FATAL_ERROR "README.md does not contain tests/readme_example.cpp verbatim; "
                      "copy the file into README's library tour")
endif()
