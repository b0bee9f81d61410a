// The helpers of the dynamics recursions' hot loops are their bodies; out-of-line calls would cost more than
// they do and make the caller's live registers spill around them.
#pragma once

#if defined(__GNUC__)
#define NTVARM_HOT_INLINE [[gnu::always_inline]] inline
#else
#define NTVARM_HOT_INLINE inline
#endif
