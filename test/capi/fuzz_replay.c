/*
 * Runs the fuzz harness (capi/fuzz/fuzz_capi.c) without libFuzzer: on every file given (the
 * inputs that once broke the library, capi/fuzz/regressions/), on every record of a packed corpus
 * (capi/fuzz/seeds.bin: 4-byte little-endian length, then the bytes, repeated; the merged corpus
 * of past fuzzing runs, covering what they reached) and then on N deterministic pseudo-random
 * inputs. Any crash fails the test; prints "N passed, 0 failed".
 *   ld_capi_fuzz_replay [-n N] [-pack SEEDS] FILE...
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv)
{
    static uint8_t buf[4096];
    unsigned long n = 200, i, runs = 0;
    uint64_t state = 0x9e3779b97f4a7c15ull;
    int a;
    for (a = 1; a < argc; ++a) {
        FILE* f;
        size_t len;
        if (!strcmp(argv[a], "-n") && a + 1 < argc) {
            n = strtoul(argv[++a], NULL, 10);
            continue;
        }
        if (!strcmp(argv[a], "-pack") && a + 1 < argc) {
            unsigned char h[4];
            f = fopen(argv[++a], "rb");
            if (!f) {
                fprintf(stderr, "cannot open %s\n", argv[a]);
                return 1;
            }
            while (fread(h, 1, 4, f) == 4) {
                len = (size_t)h[0] | ((size_t)h[1] << 8) | ((size_t)h[2] << 16) | ((size_t)h[3] << 24);
                if (len > sizeof buf || fread(buf, 1, len, f) != len) {
                    fprintf(stderr, "%s is corrupt\n", argv[a]);
                    fclose(f);
                    return 1;
                }
                LLVMFuzzerTestOneInput(buf, len);
                ++runs;
            }
            fclose(f);
            continue;
        }
        f = fopen(argv[a], "rb");
        if (!f) {
            fprintf(stderr, "cannot open %s\n", argv[a]);
            return 1;
        }
        len = fread(buf, 1, sizeof buf, f);
        fclose(f);
        LLVMFuzzerTestOneInput(buf, len);
        ++runs;
    }
    for (i = 0; i < n; ++i) {
        size_t len, k;
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        len = (size_t)(state >> 33) % 600;
        for (k = 0; k < len; ++k) {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            buf[k] = (uint8_t)(state >> 56);
        }
        LLVMFuzzerTestOneInput(buf, len);
        ++runs;
    }
    printf("%lu passed, 0 failed\n", runs);
    return 0;
}
