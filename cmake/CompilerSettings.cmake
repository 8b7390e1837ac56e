# Warnings, -Werror and sanitizers applied to every target of the project.
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# Nothing here relies on interposing symbols, so let calls between the engine library's own
# exported functions be direct (and inlinable) instead of going through the PLT.
add_compile_options(-fno-semantic-interposition)
# GCC 12 at -O3 reports -Wrestrict on std::string concatenation that cannot overlap
# (GCC bug 105329, fixed in GCC 13); Debian 12 ships GCC 12.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
# Each target's sources compiled in batches (unity builds): most translation units here spend
# more time parsing the same headers (the standard library, GLM, Embree, OpenImageIO) than
# compiling their own code, and from scratch the batches build in about a third of the time
# (the OpenGL backend: 31 s of processor time against 94 s). -DCMAKE_UNITY_BUILD=OFF compiles
# file by file, which rebuilds less after a one-file change. Code therefore keeps its
# file-local names distinct within a target.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # In a batch every source is an included file, for which GCC warns of a class with a member
  # of a type from an anonymous namespace, as it would in a header; here it is only one file's.
  add_compile_options(-Wno-subobject-linkage)
endif()
if(ENGINE_WERROR)
  add_compile_options(-Werror)
endif()
if(ENGINE_SANITIZE)
  # -O1 with line tables only (after the build type's flags, so these win): at the usual -O2 -g
  # the sanitizers' instrumentation made compiling three times as slow (the scene loader: 119 s
  # of processor time against 41 s), which was most of CI's time, while the stack traces keep
  # their files and lines.
  add_compile_options(-O1 -g1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ENGINE_FUZZ)
  # Coverage for libFuzzer in every target (the fuzz targets link only the parsers' libraries
  # and the engine core), the sanitizers as in ENGINE_SANITIZE. Undefined behaviour aborts, so
  # that libFuzzer keeps the input.
  add_compile_options(-O1 -g1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  if(ENGINE_FUZZ_RUNTIME)
    # Linked into every binary and shared library in place of the sanitizers' own runtimes.
    # Such runtimes (atheris's asan_with_fuzzer.so) leave out UBSan's C++ part, which holds the
    # handlers of its vptr and function checks.
    add_compile_options(-fno-sanitize=vptr,function)
    get_filename_component(engine_fuzz_runtime_dir "${ENGINE_FUZZ_RUNTIME}" DIRECTORY)
    add_link_options("${ENGINE_FUZZ_RUNTIME}" "-Wl,-rpath,${engine_fuzz_runtime_dir}")
  else()
    # The shared runtime, so that the engine core (a shared library linked with --no-undefined)
    # finds the sanitizers' symbols too; -fsanitize=fuzzer is added to the fuzz targets' link.
    # The loader finds that runtime in clang's resource folder, which is on no search path.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-resource-dir OUTPUT_VARIABLE engine_clang_resource_dir
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    add_link_options(-fsanitize=address,undefined -shared-libasan "-Wl,-rpath,${engine_clang_resource_dir}/lib/linux")
  endif()
endif()
