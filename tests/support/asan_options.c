/* Linked into the GL tests of the sanitizer build; the CLI test sets the same through
 * ASAN_OPTIONS. GCC 12's LeakSanitizer walks glibc's dynamic TLS vector as address ranges, and
 * an entry left by Mesa's threads can read as 0x9a0-0x1800001aa2 (it came and went with the
 * length of the build path): LSan's tracer then dies of SIGSEGV at exit, after every test has
 * passed. Not tracking dynamic TLS avoids it; leaks are still found and reported. */
const char* __asan_default_options(void);

const char* __asan_default_options(void) { return "intercept_tls_get_addr=0"; }
