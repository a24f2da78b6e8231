# The firmware's footprint, read from the ELF itself (not from what the
# firmware prints about itself), against its budget:
#   RAM:   the engine + the frame buffer + the reserved stack < RAM_BUDGET
#   flash: every section loaded from flash (.vectors, .text, .ARM.*, init
#          arrays, .data's initial values) < FLASH_BUDGET
# and prints arm-none-eabi-size's .text/.data/.bss.
#
#   cmake -DSIZE=<arm-none-eabi-size> -DNM=<arm-none-eabi-nm> -DELF=<image>
#         -DRAM_BUDGET=<B> -DFLASH_BUDGET=<B> -P check_footprint.cmake
cmake_minimum_required(VERSION 3.20)

include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/script_args.cmake)
didslam_require_vars(check_footprint SIZE NM ELF RAM_BUDGET FLASH_BUDGET)
if(NOT EXISTS "${ELF}")
  message(FATAL_ERROR "check_footprint: FAIL — no image ${ELF}")
endif()

execute_process(COMMAND ${SIZE} ${ELF} RESULT_VARIABLE rc OUTPUT_VARIABLE berkeley)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_footprint: ${SIZE} failed on ${ELF}")
endif()
string(STRIP "${berkeley}" berkeley)
message(STATUS "check_footprint: arm-none-eabi-size:\n${berkeley}")

# Per section (System V format): "name size addr".
execute_process(COMMAND ${SIZE} -A -d ${ELF} OUTPUT_VARIABLE sysv)
string(REPLACE "\n" ";" lines "${sysv}")
set(flash 0)
set(stack 0)
foreach(line IN LISTS lines)
  if(line MATCHES "^(\\.[A-Za-z_.]+)[ ]+([0-9]+)[ ]+([0-9]+)")
    set(name ${CMAKE_MATCH_1})
    set(bytes ${CMAKE_MATCH_2})
    set(addr ${CMAKE_MATCH_3})
    # Loaded from flash: everything linked below RAM (0x20000000), and .data.
    if(name STREQUAL ".data" OR addr LESS 536870912)
      if(NOT name MATCHES "^\\.(comment|debug|ARM\\.attributes)")
        math(EXPR flash "${flash} + ${bytes}")
      endif()
    endif()
    if(name STREQUAL ".stack")
      set(stack ${bytes})
    endif()
  endif()
endforeach()

# Symbol sizes of the two big statics (nm -S: address size type name).
execute_process(COMMAND ${NM} -S -C ${ELF} OUTPUT_VARIABLE symbols)
string(REPLACE "\n" ";" symbols "${symbols}")
set(engine "")
set(frame "")
foreach(line IN LISTS symbols)
  if(line MATCHES "^[0-9a-f]+ ([0-9a-f]+) [bBdD] .*g_engine$")
    math(EXPR engine "0x${CMAKE_MATCH_1}")
  elseif(line MATCHES "^[0-9a-f]+ ([0-9a-f]+) [bBdD] .*g_frame_buffer$")
    math(EXPR frame "0x${CMAKE_MATCH_1}")
  endif()
endforeach()
if(engine STREQUAL "" OR frame STREQUAL "" OR stack EQUAL 0)
  message(FATAL_ERROR "check_footprint: FAIL — g_engine (${engine}), g_frame_buffer (${frame}) "
                      "or .stack (${stack}) not found in ${ELF}")
endif()
math(EXPR ram "${engine} + ${frame} + ${stack}")
message(STATUS "check_footprint: RAM engine ${engine} + frame buffer ${frame} + stack ${stack} = ${ram} B "
               "(budget < ${RAM_BUDGET}); flash ${flash} B (budget < ${FLASH_BUDGET})")
set(failed "")
if(NOT ram LESS RAM_BUDGET)
  string(APPEND failed " RAM ${ram} >= ${RAM_BUDGET};")
endif()
if(NOT flash LESS FLASH_BUDGET)
  string(APPEND failed " flash ${flash} >= ${FLASH_BUDGET};")
endif()
if(failed)
  message(FATAL_ERROR "check_footprint: FAIL —${failed}")
endif()
message(STATUS "check_footprint: PASS")
