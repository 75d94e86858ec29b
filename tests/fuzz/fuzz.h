/* fuzz.h: the contract between a fuzz target and its drivers.  A target
 * defines LLVMFuzzerTestOneInput (libFuzzer's entry point: it must accept
 * any bytes, and crash, hang or trip a sanitizer only on a bug) and
 * fuzz_seeds, a NULL-terminated list of valid inputs to mutate from.  It
 * is linked either with libFuzzer (clang -fsanitize=fuzzer) or with
 * driver.c, a bounded random-mutation loop for `make test`. */
#ifndef RATTLE_FUZZ_H
#define RATTLE_FUZZ_H

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
extern const char *const fuzz_seeds[];

#endif
