// Force-included (CMakeLists.txt) when GCC 12 compiles for AVX-512. Its AVX-512 intrinsics headers give
// false -Wmaybe-uninitialized ('__Y' of the _mm512_undefined_* idiom, GCC bug 105593) and -Warray-bounds
// (8-wide loads on dead paths of Eigen's assignment loops for 4-vectors) warnings wherever Eigen's
// AVX-512 code is inlined. These warnings are reported at lines of the intrinsics headers, so parsing
// those headers once with the two warnings ignored silences exactly them and nothing in our code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <immintrin.h>
#pragma GCC diagnostic pop
