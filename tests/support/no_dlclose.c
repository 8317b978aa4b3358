/* Preloaded into the GL tests of the sanitizer build. Mesa's driver keeps a few allocations
 * until its library is unloaded; after eglTerminate the loader dlcloses it, and LeakSanitizer
 * then reports them from "<unknown module>" frames: the driver's own data that pointed at them
 * is gone. Keeping every library mapped keeps them reachable, as they are in a normal run. */
int dlclose(void* handle) {
    (void)handle;
    return 0;
}
