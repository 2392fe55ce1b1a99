// Where the tests find the built programs and the committed data. CMake writes the values into
// one small generated file (test_paths.cpp in the build tree, suites/CMakeLists.txt), so that no
// other test object has a path of the checkout on its compile line: a fresh clone of a commit
// built before takes every test object from the compiler cache, compiling only that file.
#pragma once

namespace envmap::test::paths {

extern const char* const cli;          // envmap-conform
extern const char* const oracleTests;  // the oracle_tests program
extern const char* const goldens;      // goldens/
extern const char* const testData;     // suites/oracle/data/

}  // namespace envmap::test::paths

#define ENVMAP_CLI ::envmap::test::paths::cli
#define ENVMAP_ORACLE_TESTS ::envmap::test::paths::oracleTests
#define ENVMAP_GOLDENS ::envmap::test::paths::goldens
#define ENVMAP_TEST_DATA ::envmap::test::paths::testData
