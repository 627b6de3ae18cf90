# ctest driver: proves by symbol tables that code cannot reach the heap, exceptions or RTTI.
# Inputs:
#   NM        arm-none-eabi-nm
#   FILES     '|'-separated objects, archives or images
#   MODE      "undefined": look at the symbols the files reference (nm -u): for libraries,
#                          whose references the final link would resolve from libc/libstdc++
#             "all":       look at every symbol of a linked image (nm): for .elf files, where
#                          a present allocator means something linked it in
#   EXPECT    "absent" (default; pass when no forbidden symbol is found) or "present" (pass
#             only when one is found: the negative control that shows the check can fail)
# Forbidden: the C allocator (malloc, calloc, realloc, free, their newlib _r forms, _sbrk),
# C++ operator new/delete (any overload: _Znw*, _Zna*, _Zdl*, _Zda*), exception machinery
# (__cxa_throw, __cxa_allocate_exception, __cxa_begin_catch, __cxa_rethrow, _Unwind_Resume,
# __gxx_personality_v0) and RTTI objects (typeinfo _ZTI*, typeinfo names _ZTS*).
set(_forbidden "^(malloc|calloc|realloc|free|_malloc_r|_calloc_r|_realloc_r|_free_r|_sbrk|_sbrk_r|_Znw.*|_Zna.*|_Zdl.*|_Zda.*|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__cxa_rethrow|_Unwind_Resume|__gxx_personality_v0|_ZTI.*|_ZTS.*)$")
if(NOT EXPECT)
  set(EXPECT absent)
endif()
string(REPLACE "|" ";" _files "${FILES}")
set(_found "")
foreach(_file IN LISTS _files)
  if(NOT EXISTS "${_file}")
    message(FATAL_ERROR "no such file: ${_file} (not built?)")
  endif()
  if(MODE STREQUAL "undefined")
    set(_args -u)
  else()
    set(_args "")
  endif()
  execute_process(COMMAND ${NM} ${_args} "${_file}" OUTPUT_VARIABLE _out RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${_file}")
  endif()
  string(REPLACE "\n" ";" _lines "${_out}")
  set(_count 0)
  foreach(_line IN LISTS _lines)
    # nm lines: "[address] TYPE name"; archive member headers end with ':'.
    string(REGEX REPLACE "^.* " "" _symbol "${_line}")
    if(_symbol STREQUAL "" OR _symbol MATCHES ":$")
      continue()
    endif()
    math(EXPR _count "${_count} + 1")
    if(_symbol MATCHES "${_forbidden}")
      list(APPEND _found "${_symbol} (${_file})")
    endif()
  endforeach()
  message("${_file}: ${_count} ${MODE} symbols checked")
endforeach()
list(REMOVE_DUPLICATES _found)
if(EXPECT STREQUAL "absent")
  if(_found)
    list(JOIN _found "\n  " _text)
    message(FATAL_ERROR "forbidden symbols (heap, exceptions or RTTI):\n  ${_text}")
  endif()
  message("no heap, exception or RTTI symbols")
else()
  if(NOT _found)
    message(FATAL_ERROR "expected a forbidden symbol and found none: the check is blind")
  endif()
  list(JOIN _found ", " _text)
  message("found as expected: ${_text}")
endif()
