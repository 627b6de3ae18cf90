# Cross builds only: a QEMU image that runs hal's codecs, supervisor and MCU bus on the emulated
# Cortex-M and reports instructions per frame operation (a test image, not a hal library: it
# uses firmware/target's runtime). hal/ is configured before firmware/, which defines
# hqpctl_add_firmware_image(), so the image is declared at the end of the top-level directory.
if(NOT HQPCTL_HOST)
  set(HQPCTL_HAL_TARGET_CHECK_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/hal_target_check.cpp CACHE INTERNAL "")
  function(hqpctl_hal_add_target_check)
    if(COMMAND hqpctl_add_firmware_image)
      hqpctl_add_firmware_image(NAME hal_target_check SOURCES ${HQPCTL_HAL_TARGET_CHECK_SOURCE}
        LIBS hqpctl_hal COUNT_INSTRUCTIONS OUTPUT_REGEX "hal target checks: all passed")
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL hqpctl_hal_add_target_check)
endif()
