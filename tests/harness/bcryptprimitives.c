/*
 * A stand-in bcryptprimitives.dll for running Rust-built Windows DLLs under Wine 8, which
 * lacks it: Rust's standard library (1.78 and later) imports ProcessPrng from it for its
 * random seeds (HashMap keys). Windows 10 and later ship the real one; this one is only
 * put next to the test harness (tests/test_platforms.py), never into an FMU.
 *
 * ProcessPrng fills a buffer with cryptographically random bytes and always succeeds; here
 * on top of RtlGenRandom (exported by advapi32 as SystemFunction036), which Wine has.
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
