/* freq_modal_impl.h - what the tests of the modal solver reach inside it
 * (src/frequency/freq_modal.c). */
#ifndef MHF_FREQ_MODAL_IMPL_H
#define MHF_FREQ_MODAL_IMPL_H

/* The instruction set of the modal factors and the arithmetic of the
 * product back to the outputs, forced: tests only (every variant must give
 * the same bits and both products the right answer, whatever this machine
 * would choose). Not thread-safe; the library never sets them. */
enum { MHF__ISA_AUTO = -1, MHF__ISA_BASE, MHF__ISA_AVX2, MHF__ISA_AVX512 };
extern int mhf__modal_isa; /* MHF__ISA_*; a variant this CPU lacks: the base */
/* -1: by size; 0: ZGEMM; 1: DGEMM of split factors; 2: the small product's
 * own loop (fused multiply-adds where the CPU has them); 3: the same, plain
 * loops */
extern int mhf__modal_split;

/* 1 when this build and CPU have the variant */
int mhf__modal_isa_available(int isa);

#endif
