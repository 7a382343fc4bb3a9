/* Canary: a heap read one past the end. AddressSanitizer (and valgrind) must report it, or the
 * sanitizer stage that runs this is not checking anything. */
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
  volatile int *values = (volatile int *)malloc(4 * sizeof(int));
  int i, sum = 0;
  (void)argv;
  if (values == NULL) return 2;
  for (i = 0; i < 4; ++i) values[i] = i;
  sum = values[3 + argc]; /* argc >= 1: one past the end */
  printf("read %d\n", sum);
  free((void *)values);
  return 0;
}
