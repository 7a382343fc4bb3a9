/* A library the "missing" test plugin needs, deliberately left out of every search path. */
int mofb_test_missing_dependency(void) { return 42; }
