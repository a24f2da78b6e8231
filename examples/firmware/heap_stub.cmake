# The firmware's heap stub (STYLE 7, after modm's): every allocation entry
# point of newlib and libstdc++ is --wrap'ed to a __wrap_* symbol that nothing
# defines, so a firmware that calls malloc, _malloc_r, _sbrk or any operator
# new — itself, through the core, or through a library function that
# allocates (printf's stream buffers, dtoa) — fails to LINK, and the linker
# names the symbol. Releasing (free, delete) is wrapped too: it implies an
# allocation somewhere. Defines didslam_firmware_heap_stub(<target>).
set(_didslam_fw_heap_symbols
  malloc free calloc realloc reallocarray memalign aligned_alloc posix_memalign valloc pvalloc
  _malloc_r _free_r _calloc_r _realloc_r _memalign_r
  sbrk _sbrk _sbrk_r)
# operator new / delete, every overload; size_t mangles as j on 32-bit ARM.
foreach(kind w a)
  list(APPEND _didslam_fw_heap_symbols
    _Zn${kind}j _Zn${kind}jRKSt9nothrow_t _Zn${kind}jSt11align_val_t _Zn${kind}jSt11align_val_tRKSt9nothrow_t)
endforeach()
foreach(kind l a)
  list(APPEND _didslam_fw_heap_symbols
    _Zd${kind}Pv _Zd${kind}Pvj _Zd${kind}PvRKSt9nothrow_t _Zd${kind}PvSt11align_val_t
    _Zd${kind}PvjSt11align_val_t _Zd${kind}PvSt11align_val_tRKSt9nothrow_t)
endforeach()

function(didslam_firmware_heap_stub target)
  foreach(sym IN LISTS _didslam_fw_heap_symbols)
    target_link_options(${target} PRIVATE "LINKER:--wrap=${sym}")
  endforeach()
endfunction()
