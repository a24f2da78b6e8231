// Entry point of the Cortex-M7 poison link: the whole core archive is linked
// around it with every heap and exception entry point wrapped to an
// undefined __wrap_* symbol, so linking succeeds only if nothing in the core
// (or what it pulls from newlib/libstdc++) reaches for them.
int main() { return 0; }
