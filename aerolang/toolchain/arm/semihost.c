/*
 * semihost.c - ARM semihosting calls (bkpt 0xAB on M-profile), see semihost.h.
 */
#include "semihost.h"

#define SYS_WRITE0 0x04U
#define SYS_EXIT_EXTENDED 0x20U
#define ADP_STOPPED_APPLICATION_EXIT 0x20026U

static uint32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write(const char *text)
{
    (void)semihost_call(SYS_WRITE0, text);
}

static void write_hex(uint64_t v, uint32_t digits)
{
    static const char hex_digits[17] = "0123456789abcdef";
    char buf[17];
    uint32_t i;
    for (i = 0U; i < digits; i++) {
        const uint32_t shift = 4U * ((digits - 1U) - i);
        buf[i] = hex_digits[(v >> shift) & 0xFU];
    }
    buf[digits] = '\0';
    semihost_write(buf);
}

void semihost_write_hex32(uint32_t v)
{
    write_hex((uint64_t)v, 8U);
}

void semihost_write_hex64(uint64_t v)
{
    write_hex(v, 16U);
}

void semihost_write_dec(int32_t v)
{
    static const char dec_digits[11] = "0123456789";
    char buf[12];
    uint32_t i = 11U;
    /* magnitude in unsigned arithmetic, so INT32_MIN needs no special case */
    uint32_t mag = (v < 0) ? (0U - (uint32_t)v) : (uint32_t)v;
    buf[11] = '\0';
    do {
        i--;
        buf[i] = dec_digits[mag % 10U];
        mag /= 10U;
    } while (mag != 0U);
    if (v < 0) {
        i--;
        buf[i] = '-';
    }
    semihost_write(&buf[i]);
}

void semihost_exit(int32_t code)
{
    const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)code};
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    for (;;) {
        /* not reached: the debugger ends the program */
    }
}
