/* isodesign CSV rows: columns of numbers and labels written as text, on threads.

   Floats are written as C's and Python's "%.<P>g" write them (both round correctly): the
   digits come from one long double product, exact to 2^-64 relative, and whenever that
   leaves the rounding in doubt (the value lies within the error of a rounding boundary) or
   the scale is out of the exact range, from snprintf. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "iso_parallel.h"

enum { ISO_FLOAT = 0, ISO_INT = 1, ISO_LABEL = 2, ISO_TEXT = 3 };
#define ISO_EXACT_POWERS 28 /* 10^k is exact in a long double for k < 28 (5^27 < 2^64) */

static const long double iso_powers[ISO_EXACT_POWERS] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

/* digits * 10^(exponent - precision + 1) is x > 0 rounded to precision significant digits;
   0 if the long double product cannot decide the rounding. */
static int iso_digits(double x, int precision, unsigned long long* digits, int* exponent) {
  long double top = iso_powers[precision], bottom = iso_powers[precision - 1], m, floor_m, fraction;
  long double margin = top * 4e-19L; /* > 3 x the product's error, m < 10^precision */
  int e = (int)floor(log10(x)), pass, shift;
  for (pass = 0; pass < 3; ++pass) {
    shift = precision - 1 - e;
    if (shift >= ISO_EXACT_POWERS || -shift >= ISO_EXACT_POWERS) return 0;
    m = shift >= 0 ? (long double)x * iso_powers[shift] : (long double)x / iso_powers[-shift];
    if (m < bottom)
      --e;
    else if (m >= top)
      ++e;
    else
      break;
  }
  if (pass == 3) return 0;
  floor_m = floorl(m);
  fraction = m - floor_m;
  if (fabsl(fraction - 0.5L) <= margin) return 0;
  *digits = (unsigned long long)floor_m + (fraction > 0.5L);
  if ((long double)*digits >= top) { /* 9.99..95 rounds up to the next decade */
    *digits /= 10;
    ++e;
  }
  *exponent = e;
  return 1;
}

/* "%.<precision>g" of x into out (room for 40 characters); the length written. */
static int iso_format_g(double x, int precision, char* out) {
  char text[24];
  unsigned long long digits;
  int exponent, length = 0, count, i, point;
  if (!(precision >= 1 && precision <= 15) || !isfinite(x) || x == 0.0 ||
      !iso_digits(fabs(x), precision, &digits, &exponent))
    return snprintf(out, 40, "%.*g", precision, x);
  for (count = precision - 1; count >= 0; --count, digits /= 10) text[count] = '0' + digits % 10;
  count = precision;
  while (count > 1 && text[count - 1] == '0') --count; /* %g drops trailing zeros */
  if (x < 0) out[length++] = '-';
  if (exponent < -4 || exponent >= precision) {
    out[length++] = text[0];
    if (count > 1) {
      out[length++] = '.';
      for (i = 1; i < count; ++i) out[length++] = text[i];
    }
    return length + sprintf(out + length, "e%c%02d", exponent < 0 ? '-' : '+', abs(exponent));
  }
  if (exponent < 0) {
    out[length++] = '0';
    out[length++] = '.';
    for (i = -1; i > exponent; --i) out[length++] = '0';
    for (i = 0; i < count; ++i) out[length++] = text[i];
    return length;
  }
  point = exponent + 1; /* digits before the decimal point */
  for (i = 0; i < point; ++i) out[length++] = i < count ? text[i] : '0';
  if (count > point) {
    out[length++] = '.';
    for (i = point; i < count; ++i) out[length++] = text[i];
  }
  return length;
}

typedef struct {
  long count;
  int columns, precision;
  const int* kinds;
  const void* const* data;           /* per column: double*, long long*, int*, char* */
  const unsigned char* const* valid; /* per column: a row mask (0 = empty cell) or NULL */
  const long long* const* offsets;   /* ISO_TEXT: count + 1 offsets into data; else NULL */
  const char* const* const* labels;  /* ISO_LABEL: per column, its NUL-terminated texts */
  long width;                        /* bytes reserved per row in out */
  char terminator;                   /* written after each row, unless 0 */
  char* out;
  long long* lengths; /* per row: bytes written */
} iso_rows;

static long iso_rows_slice(void* context, long start, long stop) {
  iso_rows* t = (iso_rows*)context;
  long row;
  int column;
  for (row = start; row < stop; ++row) {
    char* cursor = t->out + row * t->width;
    char* begin = cursor;
    for (column = 0; column < t->columns; ++column) {
      const unsigned char* valid = t->valid[column];
      if (column) *cursor++ = ',';
      if (valid && !valid[row]) continue;
      switch (t->kinds[column]) {
        case ISO_FLOAT: {
          double value = ((const double*)t->data[column])[row];
          if (value == value) cursor += iso_format_g(value, t->precision, cursor);
          break;
        }
        case ISO_INT:
          cursor += sprintf(cursor, "%lld", ((const long long*)t->data[column])[row]);
          break;
        case ISO_LABEL: {
          const char* label = t->labels[column][((const int*)t->data[column])[row]];
          size_t size = strlen(label);
          memcpy(cursor, label, size);
          cursor += size;
          break;
        }
        default: {
          const long long* offsets = t->offsets[column];
          long long size = offsets[row + 1] - offsets[row];
          memcpy(cursor, (const char*)t->data[column] + offsets[row], size);
          cursor += size;
        }
      }
    }
    if (t->terminator) *cursor++ = t->terminator;
    t->lengths[row] = cursor - begin;
  }
  return 0;
}

/* Write count rows of the given columns, each followed by terminator (unless 0), packed
   into out (which reserves width bytes per row); offsets (count + 1) receives where each
   row starts. Returns the bytes written. */
long long isodesign_csv_rows(long count, int columns, const int* kinds, const void* const* data,
                             const unsigned char* const* valid, const long long* const* offsets,
                             const char* const* const* labels, int precision, long width,
                             char terminator, char* out, long long* starts, int threads) {
  iso_rows rows;
  long row;
  rows.count = count;
  rows.columns = columns;
  rows.precision = precision;
  rows.kinds = kinds;
  rows.data = data;
  rows.valid = valid;
  rows.offsets = offsets;
  rows.labels = labels;
  rows.width = width;
  rows.terminator = terminator;
  rows.out = out;
  rows.lengths = starts + 1;
  iso_parallel_for(iso_rows_slice, &rows, count, threads, 1024);
  starts[0] = 0; /* lengths -> offsets, moving each row left to its packed place */
  for (row = 0; row < count; ++row) {
    long long length = starts[row + 1];
    if (starts[row] != row * width) memmove(out + starts[row], out + row * width, length);
    starts[row + 1] = starts[row] + length;
  }
  return starts[count];
}
