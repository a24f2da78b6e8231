# The microcontroller configuration of the firmware (examples/firmware), as an
# initial cache: cmake -C examples/firmware/mcu_capacities.cmake ...
#
# Capacities are the library's (they reach the code only through the
# generated <didslam/build_config.hpp>), so the firmware cannot pick its own:
# the whole build is configured for it. Chosen for 256 KiB of RAM:
# - N_max 16: P is (13 + 6*16)^2 floats = 46.5 KiB; at the default 32 the
#   engine alone is ~370 KB.
# - M_max 16: it sizes only standalone validators; the engine's own is sized
#   for N_max pairs (a frame yields at most one pair per feature).
# - 32 DI-D candidates, as the default: N_max 16 < min_features_on_screen
#   (20), so candidates keep the detector's quota filled.
# - 320x240 frames (QVGA, what a DCMI sensor on an M7 board typically streams).
# FORCE: a build directory configured before without this file switches to
# it (an initial cache alone does not override entries already cached).
set(DIDSLAM_MAX_FEATURES 16 CACHE STRING "N_max: features in the EKF state" FORCE)
set(DIDSLAM_MAX_PAIRS 16 CACHE STRING "M_max: matched pairs one validation call takes" FORCE)
set(DIDSLAM_MAX_CANDIDATES 32 CACHE STRING "DI-D candidates tracked at once" FORCE)
# - 8 relocalisation points (148 B each), not 32: 32 would take the RAM past
#   160 KiB; 8 is the least pose check (min_inliers) a relocalisation needs.
set(DIDSLAM_MAX_RELOC_POINTS 8 CACHE STRING "world points the relocalisation map keeps" FORCE)
set(DIDSLAM_MAX_IMAGE_WIDTH 320 CACHE STRING "largest frame width, pixels" FORCE)
set(DIDSLAM_MAX_IMAGE_HEIGHT 240 CACHE STRING "largest frame height, pixels" FORCE)
set(DIDSLAM_DEFAULT_SCALAR float CACHE STRING "scalar of didslam::Config: float or double" FORCE)
# - No rolled patches: 16 x ~370 B of neighbourhoods would take the RAM past
#   160 KiB; the firmware's sequence does not roll (a board on a rolling
#   vehicle wants them on and the bytes found elsewhere).
set(DIDSLAM_ROLLED_PATCHES OFF CACHE BOOL "features keep a neighbourhood to be matched rolled" FORCE)
# - No fast-motion policies (motion-field detection and promotion, the
#   widened search, the adaptive process noise): ~4 KB of flash, which the
#   Cortex-M4 build (160 KiB) does not have, for motion the firmware's
#   smooth rail does not make. A board on a hand-held or flying camera wants
#   them on and the bytes found elsewhere.
set(DIDSLAM_FAST_MOTION OFF CACHE BOOL "the policies for fast real motion" FORCE)
