"""The C toolchain drivers, apart from the code generator (aerolang.backends.c): the cffi loader,
the back-to-back harness, the Cortex-M build and QEMU runner, the size/stack report and the MISRA
run, with the cffi build cache and the import of generated files they share with the simulator."""
