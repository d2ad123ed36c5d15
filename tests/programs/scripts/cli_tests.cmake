# The command-line checks every program gets (examples/common/cli.hpp, README.md "Options"):
#   kintraj_cli_tests(<program> [SUBCOMMAND <name>]
#     HELP_REGEX <regex>                       --help: exit 0, stdout matches (and shows "Example:")
#     TYPO <args...>      TYPO_REGEX <regex>   a misspelt option: exit 2, one line naming it
#     [ENUM <args...>     ENUM_REGEX <regex>]  a bad enum value: exit 2, one line listing the valid names
#     [MISSING <args...>  MISSING_REGEX <regex> [MISSING_RC 1|2]]  a missing input path: named
#     [FAST_SECONDS <s>])                      the failures must come within s seconds (default 30: a hang guard; on a machine at load 7 on 2 cores a 0.2 s-CPU usage error took 7-23 s of wall time)
# and --version must print "<program> <PROJECT_VERSION>".  Tests: programs.<program>.cli.*.
set(KINTRAJ_CLI_RUN_EXPECT "${CMAKE_CURRENT_LIST_DIR}/run_expect.cmake")

function(_kintraj_cli_case prog name rc stdout_regex stderr_regex max_s)
  string(REPLACE ";" "|" _a "${ARGN}")
  add_test(NAME programs.${prog}.cli.${name}
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:${prog}> "-DARGS=${_a}" -DEXPECT_RC=${rc}
            "-DSTDOUT_REGEX=${stdout_regex}" "-DSTDERR_REGEX=${stderr_regex}" -DMAX_SECONDS=${max_s}
            -P "${KINTRAJ_CLI_RUN_EXPECT}")
  set_tests_properties(programs.${prog}.cli.${name} PROPERTIES TIMEOUT 60 LABELS programs)
endfunction()

function(kintraj_cli_tests prog)
  cmake_parse_arguments(C "" "SUBCOMMAND;HELP_REGEX;TYPO_REGEX;ENUM_REGEX;MISSING_REGEX;MISSING_RC;FAST_SECONDS"
                        "TYPO;ENUM;MISSING" ${ARGN})
  if(NOT TARGET ${prog})
    return()
  endif()
  if(NOT C_MISSING_RC)
    set(C_MISSING_RC 2)
  endif()
  if(NOT C_FAST_SECONDS)
    set(C_FAST_SECONDS 30)
  endif()
  set(_p "")
  set(_sub "")
  if(C_SUBCOMMAND)
    set(_p "${C_SUBCOMMAND}_")
    set(_sub ${C_SUBCOMMAND})
  endif()
  string(REPLACE "." "\\." _v "${PROJECT_VERSION}")
  _kintraj_cli_case(${prog} ${_p}help 0 "${C_HELP_REGEX}.*Example:\n  ${prog} ${_sub}" "" 0 ${_sub} --help)
  if(NOT C_SUBCOMMAND)
    _kintraj_cli_case(${prog} version 0 "^${prog} ${_v}\n$" "" 0 --version)
  endif()
  _kintraj_cli_case(${prog} ${_p}typo 2 "" "^${prog}: .*${C_TYPO_REGEX}" ${C_FAST_SECONDS} ${C_TYPO})
  if(C_ENUM)  # programs without an enumerated option have no such case
    _kintraj_cli_case(${prog} ${_p}bad_enum 2 "" "^${prog}: .*${C_ENUM_REGEX}" ${C_FAST_SECONDS} ${C_ENUM})
  endif()
  if(C_MISSING)  # a subcommand without input paths has no such case
    _kintraj_cli_case(${prog} ${_p}missing_path ${C_MISSING_RC} "" "^${prog}: .*${C_MISSING_REGEX}" ${C_FAST_SECONDS} ${C_MISSING})
  endif()
endfunction()
