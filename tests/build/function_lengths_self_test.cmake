# The function-length checker finds what it must: a fixture with a 121-line function among
# others that must not be counted as one (a 120-line constructor with braced member
# initializers, braces in comments and strings, a class with an inline method, a lambda, a
# template, an enum) is reported with exactly that function, and without it the checker passes.
#   cmake -DCHECKER=... -DWORK_DIR=... -P function_lengths_self_test.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}/src")
set(body "")
foreach(i RANGE 1 119)
  string(APPEND body "  x += ${i};\n")
endforeach()
# 121 lines: the head, 119 statements, the closing brace.
set(too_long "int tooLong(int x) {\n${body}}\n")
# 120 lines: the head, the initializers' line, 117 statements, the closing brace.
set(ctor_body "")
foreach(i RANGE 1 117)
  string(APPEND ctor_body "  n_ += ${i};\n")
endforeach()
set(fine [=[
// a comment with an opening brace { that does not open anything
namespace fixture {
enum class Kind { A, B };
template <class T> struct Box {
  T value{};
  int get() const { return 1; }
};
const char* text = "} {{";
class Counter {
 public:
  Counter(int n);
 private:
  int n_;
  int m_;
};
]=])
string(APPEND fine "Counter::Counter(int n)\n    : n_{n}, m_(n) {\n${ctor_body}}\n")
string(APPEND fine "auto twice = [](int v) { return 2 * v; };\n}  // namespace fixture\n")
file(WRITE "${WORK_DIR}/src/fine.cpp" "${fine}")
file(WRITE "${WORK_DIR}/src/long.cpp" "namespace fixture {\n${too_long}}  // namespace fixture\n")
execute_process(COMMAND "${CHECKER}" 120 "${WORK_DIR}" src RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 1 OR NOT out MATCHES "src/long.cpp:2 tooLong 121 lines" OR out MATCHES "fine.cpp")
  message(FATAL_ERROR "expected exactly tooLong (121 lines) reported, exit 1; got exit ${rc}:\n${out}")
endif()
file(REMOVE "${WORK_DIR}/src/long.cpp")
execute_process(COMMAND "${CHECKER}" 120 "${WORK_DIR}" src RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "expected the 120-line constructor and the rest to pass; got exit ${rc}:\n${out}")
endif()
execute_process(COMMAND "${CHECKER}" 119 "${WORK_DIR}" src RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 1 OR NOT out MATCHES "Counter::Counter 120 lines")
  message(FATAL_ERROR "expected the constructor (120 lines) over a limit of 119; got exit ${rc}:\n${out}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
message("the checker reports the 121-line function and only it")
