/*
 * A stand-in bcryptprimitives.dll for running glfx's Windows binaries under Wine 8.0.
 *
 * Why: Rust's std (1.78 and later) imports ProcessPrng from bcryptprimitives.dll for its random
 * numbers (HashMap seeds). Windows 10/11 ships that DLL; Wine 8.0 (Debian 12) does not, so every
 * Rust .exe fails to load there. This DLL exports ProcessPrng and forwards it to
 * SystemFunction036 (RtlGenRandom) in advapi32, which Wine has.
 *
 * Only for Wine: scripts/windows_check.sh builds it with mingw and puts it next to the .exe. It is
 * not part of the release zip (real Windows has the real DLL).
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
