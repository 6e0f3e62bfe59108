# Fails when an object compiled for a wider instruction set (a sweep-loop variant, intent/irl/CMakeLists.txt)
# defines a global symbol outside NAMESPACE: the linker may pick such a copy of a shared inline function
# (a std:: or Eigen template the compiler did not inline) for every caller, and code built for any x86-64
# CPU would then run AVX-512 instructions.
#   cmake -DNM=nm -DOBJECTS="a.o|b.o" -DNAMESPACE=intent::irl::detail::x86_64_v4 -P check_isa_objects.cmake
string(REPLACE "|" ";" objects "${OBJECTS}")
foreach(object ${objects})
  execute_process(COMMAND ${NM} -C --defined-only ${object} OUTPUT_VARIABLE symbols RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${NM} could not read ${object}")
  endif()
  string(REPLACE "\n" ";" lines "${symbols}")
  foreach(line ${lines})
    # "ADDRESS TYPE NAME": upper-case types, u (unique) and i (indirect) are visible to other objects.
    if(line MATCHES "^[0-9a-f]* ([A-Zui]) (.*)$")
      set(name "${CMAKE_MATCH_2}")
      string(FIND "${name}" "${NAMESPACE}::" at)
      # The personality routine's reference is data that every object defines alike.
      if(NOT at EQUAL 0 AND NOT name STREQUAL "DW.ref.__gxx_personality_v0")
        message(FATAL_ERROR "${object} defines '${name}' outside ${NAMESPACE}: a copy compiled for its wider "
                            "instruction set could be linked into code for any CPU (intent/irl/sweep_loops.hpp)")
      endif()
    endif()
  endforeach()
endforeach()
