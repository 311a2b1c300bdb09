/* mhf/export.h - MHF_API marks what libmhf.so exports.
 *
 * The library is compiled with hidden visibility: only the declarations of
 * include/mhf/ that carry MHF_API are visible to programs that link
 * libmhf.so; the internal mhf__ functions are not. */
#ifndef MHF_EXPORT_H
#define MHF_EXPORT_H

#if defined(__GNUC__) || defined(__clang__)
#define MHF_API __attribute__((visibility("default")))
#else
#define MHF_API
#endif

#endif
