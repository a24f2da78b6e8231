// Whether the tests are built for a slow target: run under an emulator
// (qemu-user in the cross builds: ~30x slower, float in software) or built
// with the sanitizers (ASan + UBSan: several times slower). There the
// Monte-Carlo tests run fewer trials (each says how many) and timings are
// not taken; every check that the target's arithmetic, ABI, C library or a
// memory error could break still runs. tests/CMakeLists.txt sets the macros.
#pragma once

#ifndef DIDSLAM_TEST_UNDER_EMULATOR
#define DIDSLAM_TEST_UNDER_EMULATOR 0
#endif
#ifndef DIDSLAM_TEST_SANITIZED
#define DIDSLAM_TEST_SANITIZED 0
#endif

namespace didslam::test {

constexpr bool kUnderEmulator = DIDSLAM_TEST_UNDER_EMULATOR != 0;
constexpr bool kSanitized = DIDSLAM_TEST_SANITIZED != 0;
constexpr bool kSlowBuild = kUnderEmulator || kSanitized;

}  // namespace didslam::test
