/*
 * semihost.h - ARM semihosting for the bare-metal test harness: text output to the
 * debugger's console and an exit code, with no C library I/O and no heap.
 */
#ifndef AERO_SEMIHOST_H
#define AERO_SEMIHOST_H

#include <stdint.h>

/* Writes a NUL-terminated string (SYS_WRITE0). */
void semihost_write(const char *text);

/* Writes v as exactly 8 / 16 lowercase hex digits. */
void semihost_write_hex32(uint32_t v);
void semihost_write_hex64(uint64_t v);

/* Writes v in decimal, with a leading '-' when negative. */
void semihost_write_dec(int32_t v);

/* Ends the program; code becomes the emulator's exit status (SYS_EXIT_EXTENDED). */
void semihost_exit(int32_t code);

#endif /* AERO_SEMIHOST_H */
