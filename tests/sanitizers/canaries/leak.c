/* Canary: a block that is never freed. LeakSanitizer must report it. */
#include <stdio.h>
#include <stdlib.h>

static void *volatile sink;

int main(void) {
  sink = malloc(64);
  printf("allocated %p\n", sink);
  sink = NULL; /* the last pointer to it is gone */
  return 0;
}
