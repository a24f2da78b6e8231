// Whether the tests run under an emulator (qemu-user in the cross builds),
// where the synthetic camera and the double arithmetic run ~30x slower.
// There, studies whose result depends on the algorithm and not on the
// target (the moving-object study of the validators, timings) are left to
// the host, and Monte-Carlo tests run fewer trials; every check that the
// target's arithmetic, ABI or C library could break still runs.
#pragma once

#ifndef DIDSLAM_TEST_UNDER_EMULATOR
#define DIDSLAM_TEST_UNDER_EMULATOR 0
#endif

namespace didslam::test {

constexpr bool kUnderEmulator = DIDSLAM_TEST_UNDER_EMULATOR != 0;

}  // namespace didslam::test
