#pragma once
/// Always-on check for programmer errors (preconditions the caller must meet), in the spirit
/// of DRAKE_DEMAND. Input errors are reported by the loaders, never through this macro.

#include <cstdio>
#include <cstdlib>

#define TB_DEMAND(condition)                                                                 \
  do {                                                                                       \
    if (!(condition)) {                                                                      \
      std::fprintf(stderr, "%s:%d: TB_DEMAND(%s) failed\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)
