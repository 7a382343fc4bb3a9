/* Canary: signed integer overflow. UndefinedBehaviorSanitizer must report it. */
#include <limits.h>
#include <stdio.h>

int main(int argc, char **argv) {
  volatile int big = INT_MAX;
  int result;
  (void)argv;
  result = big + argc; /* argc >= 1 */
  printf("%d\n", result);
  return 0;
}
