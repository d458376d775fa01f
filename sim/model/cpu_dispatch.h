// Runtime dispatch between an AVX2 and a baseline build of a hot loop (GCC function
// multi-versioning): one binary runs everywhere and uses AVX2 where the CPU has it.
// Not under ThreadSanitizer: the dispatch resolver runs while the program is being loaded,
// before TSan's runtime is up, and its instrumented code crashed there (every TSan binary
// segfaulted at start). GCC says TSan with __SANITIZE_THREAD__, clang with __has_feature.
#pragma once

#if defined(__SANITIZE_THREAD__)
#define WETSIM_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define WETSIM_TSAN 1
#endif
#endif

#if defined(WETSIM_TSAN)
#define WETSIM_CLONES
#else
#define WETSIM_CLONES __attribute__((target_clones("avx2", "default")))
#endif
