# Post-processing of the code /usr/bin/antlr4 (4.7.2) generates, run by the build right after it
# (grammar/CMakeLists.txt): the lexer's and the parser's ATNs are deserialised on first
# construction instead of in a static initialiser, so that a `mien` process that never parses
# (`mien --version`, `mien explain`) does not pay for them (docs/performance.md, "Start-up").
#
# ANTLR 4.7.2's C++ template defines, for each recogniser class C,
#     C::Initializer C::_init;
# a static object whose constructor fills the token names and deserialises the ATN. This script
# removes that definition and makes the first line of C's constructor a function-local static
# `C::Initializer` instead (initialised once, thread-safely, on first use; C++11 [stmt.dcl]).
# Every pattern must match exactly once: a different ANTLR template fails the build here, with
# the file named, rather than producing a recogniser without an ATN.
#   cmake -DFILE=<generated .cpp> -DCLASS=<class name> -P antlr_lazy_init.cmake
cmake_minimum_required(VERSION 3.16)
if(NOT DEFINED FILE OR NOT DEFINED CLASS)
  message(FATAL_ERROR "antlr_lazy_init.cmake: pass -DFILE=<generated .cpp> -DCLASS=<class>")
endif()
file(READ "${FILE}" text)

# Counts the occurrences of the literal `needle` in `haystack`.
function(count_literal haystack needle out)
  set(n 0)
  set(rest "${haystack}")
  string(LENGTH "${needle}" len)
  while(TRUE)
    string(FIND "${rest}" "${needle}" at)
    if(at EQUAL -1)
      break()
    endif()
    math(EXPR n "${n} + 1")
    math(EXPR from "${at} + ${len}")
    string(SUBSTRING "${rest}" ${from} -1 rest)
  endwhile()
  set(${out} ${n} PARENT_SCOPE)
endfunction()

set(static_init "${CLASS}::Initializer ${CLASS}::_init;")
count_literal("${text}" "${static_init}" n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "antlr_lazy_init.cmake: ${FILE}: expected one '${static_init}', found ${n}; "
                      "the ANTLR template changed, review grammar/antlr_lazy_init.cmake")
endif()
string(REPLACE "${static_init}"
       "// ${CLASS}::_init is constructed on first use, in the constructor (grammar/antlr_lazy_init.cmake)."
       text "${text}")

# The constructor: `C::C(CharStream *input) : Lexer(input) {` or `(TokenStream *input) : Parser(input) {`.
string(REGEX MATCHALL "${CLASS}::${CLASS}\\([A-Za-z]+ \\*input\\) : [A-Za-z]+\\(input\\) {" ctors "${text}")
list(LENGTH ctors n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "antlr_lazy_init.cmake: ${FILE}: expected one constructor '${CLASS}::${CLASS}(... *input)', "
                      "found ${n}; the ANTLR template changed, review grammar/antlr_lazy_init.cmake")
endif()
string(REPLACE "${ctors}"
       "${ctors}\n  static ${CLASS}::Initializer lazy_init;  // The ATN, deserialised once, on first construction."
       text "${text}")
file(WRITE "${FILE}" "${text}")
