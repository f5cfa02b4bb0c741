// GENCODE_HOT: forced inlining on the mixed decoder's hot paths in the native library (a call
// there was a tenth of the time of some of them), a plain inline hint in the size-first
// WebAssembly core (GENCODE_SMALL_DECODER, web/CMakeLists.txt), where each inlined copy costs
// bytes of a module with a size goal.
#pragma once

#ifdef GENCODE_SMALL_DECODER
#define GENCODE_HOT inline
#else
#define GENCODE_HOT [[gnu::always_inline]] inline
#endif
