/* isodesign: the one thread pool of the package's batched C kernels.

   iso_parallel_for splits [0, count) into contiguous slices, one per thread, runs body on
   each (the first slice on the calling thread) and returns the sum of the bodies' results.
   Below min_per_thread items per thread it runs on the calling thread alone; a slice whose
   thread cannot be created runs on the calling thread. Slices are independent, so the
   results do not depend on the thread count. */
#ifndef ISO_PARALLEL_H
#define ISO_PARALLEL_H

#include <pthread.h>

#define ISO_MAX_THREADS 64

typedef long (*iso_slice_body)(void* context, long start, long stop);

typedef struct {
  iso_slice_body body;
  void* context;
  long start, stop, result;
} iso_slice;

static void* iso_run_slice(void* data) {
  iso_slice* slice = (iso_slice*)data;
  slice->result = slice->body(slice->context, slice->start, slice->stop);
  return 0;
}

static long iso_parallel_for(iso_slice_body body, void* context, long count, int threads,
                             long min_per_thread) {
  iso_slice slices[ISO_MAX_THREADS];
  pthread_t handles[ISO_MAX_THREADS];
  int created[ISO_MAX_THREADS];
  long total = 0;
  int i;
  if (threads < 1) threads = 1;
  if (threads > ISO_MAX_THREADS) threads = ISO_MAX_THREADS;
  if (count < min_per_thread * threads) threads = 1;
  for (i = 0; i < threads; ++i) {
    slices[i].body = body;
    slices[i].context = context;
    slices[i].start = count * i / threads;
    slices[i].stop = count * (i + 1) / threads;
    slices[i].result = 0;
  }
  for (i = 1; i < threads; ++i)
    created[i] = pthread_create(&handles[i], 0, iso_run_slice, &slices[i]) == 0;
  iso_run_slice(&slices[0]);
  for (i = 1; i < threads; ++i) {
    if (created[i])
      pthread_join(handles[i], 0);
    else
      iso_run_slice(&slices[i]);
  }
  for (i = 0; i < threads; ++i) total += slices[i].result;
  return total;
}

#endif
