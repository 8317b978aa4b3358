/* Preloaded into the GL tests of the sanitizer build. Mesa's driver keeps a few allocations
 * until its library is unloaded; after eglTerminate the loader dlcloses it, and LeakSanitizer
 * then reports them from "<unknown module>" frames that no suppression can name. Keeping every
 * library mapped lets the report name the driver, so tests/support/lsan.supp can suppress it. */
int dlclose(void* handle) {
    (void)handle;
    return 0;
}
