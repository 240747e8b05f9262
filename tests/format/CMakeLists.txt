# Every C++ source of the repository is formatted with the committed .clang-format.
# Pinned to Debian 12's clang-format 14 (the set-up installs it): other versions
# format some constructs differently, so they would fail code that is clean.
find_program(OCELOT_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(OCELOT_CLANG_FORMAT)
  execute_process(COMMAND ${OCELOT_CLANG_FORMAT} --version OUTPUT_VARIABLE clang_format_version)
endif()
if(clang_format_version MATCHES "version 14\\.")
  add_test(NAME format.clang_format
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${OCELOT_CLANG_FORMAT}
            ${PROJECT_SOURCE_DIR})
else()
  message(WARNING "clang-format 14 not found (scripts/install-deps.sh installs it): "
                  "no format.clang_format test")
endif()
