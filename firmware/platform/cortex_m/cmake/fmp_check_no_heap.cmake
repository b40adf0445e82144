# Post-link check of a bare-metal image: fails if the ELF contains any allocator symbol.
# (The linker script's ASSERTs already fail the link when an allocator is pulled in; this
# re-checks the final image, defined or undefined, with nm.)
#   cmake -DNM=arm-none-eabi-nm -DELF=image.elf -P fmp_check_no_heap.cmake
if(NOT NM OR NOT ELF)
  message(FATAL_ERROR "usage: -DNM=<nm> -DELF=<image> -P fmp_check_no_heap.cmake")
endif()
execute_process(COMMAND ${NM} ${ELF} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fmp no-heap: ${NM} ${ELF} failed")
endif()
# C allocators (and newlib's reentrant _r forms), sbrk, and operator new/delete in all forms
# (_Znwj, _Znaj, _ZdlPv, _ZdaPv and their sized / nothrow / aligned variants).
set(forbidden "malloc|free|calloc|realloc|memalign|aligned_alloc|posix_memalign|valloc|pvalloc"
              "|_malloc_r|_free_r|_calloc_r|_realloc_r|_memalign_r|_sbrk|_sbrk_r|sbrk"
              "|_Znw[a-zA-Z0-9_]*|_Zna[a-zA-Z0-9_]*|_Zdl[a-zA-Z0-9_]*|_Zda[a-zA-Z0-9_]*")
string(JOIN "" forbidden ${forbidden})
string(REPLACE "\n" ";" lines "${symbols}")
set(found "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-fA-F ]* [A-Za-z] (${forbidden})$")
    list(APPEND found "${CMAKE_MATCH_1}")
  endif()
endforeach()
if(found)
  list(REMOVE_DUPLICATES found)
  string(REPLACE ";" ", " found "${found}")
  message(FATAL_ERROR "fmp no-heap: ${ELF} references allocator symbols: ${found}")
endif()
