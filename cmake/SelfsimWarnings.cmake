# selfsim_target_warnings(TARGET): the project's one warning set, for every target of the
# tree (kernel, systems, apps, plugins, tests, benchmarks). SELFSIM_WERROR turns the
# warnings into errors; it is on by default where CI=true (as in .ci/run).
set(selfsim_werror_default OFF)
if("$ENV{CI}" STREQUAL "true")
  set(selfsim_werror_default ON)
endif()
option(SELFSIM_WERROR "Treat the project's warnings as errors" ${selfsim_werror_default})

function(selfsim_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
    # C++20 designated initializers leave the members they omit at their defaults, on purpose.
    -Wno-missing-field-initializers
    # GCC 12 warns falsely about "literal" + std::string (GCC bugs 105651, 105329).
    $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-stringop-overflow -Wno-restrict -Wno-array-bounds>
    $<$<BOOL:${SELFSIM_WERROR}>:-Werror>)
endfunction()
