# selfsim_target_warnings(TARGET): the project's one warning set, for every target of the
# tree (kernel, systems, apps, plugins, tests, benchmarks). SELFSIM_WERROR (CI sets it)
# turns the warnings into errors.
option(SELFSIM_WERROR "Treat the project's warnings as errors" OFF)

function(selfsim_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
    # GCC 12 warns falsely about "literal" + std::string (GCC bug 105651).
    $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-stringop-overflow -Wno-restrict>
    $<$<BOOL:${SELFSIM_WERROR}>:-Werror>)
endfunction()
