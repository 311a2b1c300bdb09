/* suite_mpi.c - the MPI calls of `mhf suite` (cli/suite.h), built as a
 * module (mhf_mpi.so) that the tool loads only when it runs under mpirun:
 * linking MPI into the tool made every command pay its start-up. Only
 * point-to-point messages and one broadcast: rank 0 hands out the runs
 * and gathers their results (cli/suite.c). */
#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#include "suite.h"

static int m_init(int *rank, int *size) {
  /* blocking calls yield the core instead of spinning on it: the ranks
   * share the cores with the workers */
  setenv("OMPI_MCA_mpi_yield_when_idle", "1", 0);
  int provided = 0;
  if (MPI_Init_thread(NULL, NULL, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
    return -1;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return provided >= MPI_THREAD_SERIALIZED ? 0 : 1;
}

static int m_bcast_int(int *v) {
  return MPI_Bcast(v, 1, MPI_INT, 0, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

static int m_send(int dest, int tag, const void *buf, size_t len) {
  if (len > (size_t)0x7fffffff)
    return -1;
  return MPI_Send(buf, (int)len, MPI_CHAR, dest, tag, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

static int m_recv(int src, int tag, int wait, int *from, int *tag_out, char **buf, size_t *len) {
  MPI_Status st;
  int s = src < 0 ? MPI_ANY_SOURCE : src, t = tag < 0 ? MPI_ANY_TAG : tag;
  if (wait) {
    if (MPI_Probe(s, t, MPI_COMM_WORLD, &st) != MPI_SUCCESS)
      return -1;
  } else {
    int flag = 0;
    if (MPI_Iprobe(s, t, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS)
      return -1;
    if (!flag)
      return 0;
  }
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  char *b = malloc((size_t)count + 1);
  if (!b)
    return -1;
  if (MPI_Recv(b, count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, &st) != MPI_SUCCESS) {
    free(b);
    return -1;
  }
  b[count] = '\0';
  *from = st.MPI_SOURCE;
  *tag_out = st.MPI_TAG;
  *buf = b;
  *len = (size_t)count;
  return 1;
}

static void m_finalize(void) {
  MPI_Finalize();
}

__attribute__((visibility("default")))
const suite_mpi_api mhf_suite_mpi_api = {m_init, m_bcast_int, m_send, m_recv, m_finalize};
