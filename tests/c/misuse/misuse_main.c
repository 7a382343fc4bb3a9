/* The misuse battery's driver: runs every group, tallies the cases per exported function and
 * kind, prints the table, and fails if a function of the version script has no case.
 * Usage: test_misuse LIBMOFB_MAP (the linker version script, src/libmofb.map). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <mofb.h>

#include "misuse/misuse.h"

#define MAX_FUNCTIONS 256
#define MAX_NAME 64

static const char *const kind_names[MISUSE_KIND_COUNT] = {"null",    "length", "number",   "value",
                                                          "version", "order",  "callback", "io"};

struct tally_row {
  char name[MAX_NAME];
  unsigned long cases[MISUSE_KIND_COUNT];
};

static struct tally_row tally_rows[MAX_FUNCTIONS];
static size_t tally_size = 0;

static struct tally_row *tally_find(const char *name, size_t len, int create) {
  size_t i;
  for (i = 0; i < tally_size; ++i)
    if (strlen(tally_rows[i].name) == len && strncmp(tally_rows[i].name, name, len) == 0)
      return &tally_rows[i];
  if (!create || tally_size == MAX_FUNCTIONS || len >= MAX_NAME) return NULL;
  memcpy(tally_rows[tally_size].name, name, len);
  tally_rows[tally_size].name[len] = '\0';
  return &tally_rows[tally_size++];
}

void misuse_tally(misuse_kind kind, const char *call) {
  /* The function is the call text's first identifier: "mofb_env_step(obs, ...)". */
  size_t len = strcspn(call, " (");
  struct tally_row *row = tally_find(call, len, 1);
  if (row == NULL) {
    print_error("misuse_tally: cannot record \"%s\"\n", call);
    fail();
  }
  ++row->cases[kind];
}

/* The function names of the version script: lines "    mofb_name;". */
static size_t read_exported(const char *map_path, char names[][MAX_NAME], size_t max) {
  FILE *file = fopen(map_path, "r");
  char line[256];
  size_t count = 0;
  if (file == NULL) {
    fprintf(stderr, "test_misuse: cannot open the version script %s\n", map_path);
    exit(2);
  }
  while (fgets(line, sizeof line, file) != NULL && count < max) {
    const char *start = line + strspn(line, " \t");
    size_t len = strcspn(start, ";");
    if (strncmp(start, "mofb_", 5) == 0 && start[len] == ';' && len < MAX_NAME) {
      memcpy(names[count], start, len);
      names[count][len] = '\0';
      ++count;
    }
  }
  fclose(file);
  return count;
}

/* Prints the table and returns the number of exported functions without a case. */
static int report(const char *map_path) {
  static char exported[MAX_FUNCTIONS][MAX_NAME];
  const size_t num_exported = read_exported(map_path, exported, MAX_FUNCTIONS);
  unsigned long by_kind[MISUSE_KIND_COUNT] = {0};
  unsigned long total = 0;
  int missing = 0;
  size_t i, k;

  printf("\n%-36s", "function");
  for (k = 0; k < MISUSE_KIND_COUNT; ++k) printf(" %8s", kind_names[k]);
  printf(" %6s\n", "total");
  for (i = 0; i < num_exported; ++i) {
    const struct tally_row *row = tally_find(exported[i], strlen(exported[i]), 0);
    unsigned long row_total = 0;
    printf("%-36s", exported[i]);
    for (k = 0; k < MISUSE_KIND_COUNT; ++k) {
      const unsigned long n = row != NULL ? row->cases[k] : 0;
      printf(" %8lu", n);
      row_total += n;
      by_kind[k] += n;
    }
    printf(" %6lu%s\n", row_total, row_total == 0 ? "  <- NO MISUSE CASE" : "");
    total += row_total;
    if (row_total == 0) ++missing;
  }
  printf("%-36s", "all");
  for (k = 0; k < MISUSE_KIND_COUNT; ++k) printf(" %8lu", by_kind[k]);
  printf(" %6lu\n", total);

  /* A case recorded against a name the ABI does not export is a typo in the battery. */
  for (i = 0; i < tally_size; ++i) {
    size_t j;
    int found = 0;
    for (j = 0; j < num_exported && !found; ++j)
      found = strcmp(exported[j], tally_rows[i].name) == 0;
    if (!found) {
      printf("cases recorded for %s, which the version script does not export\n",
             tally_rows[i].name);
      ++missing;
    }
  }
  printf("misuse cases: %lu over %zu exported functions (%d without a case)\n", total, num_exported,
         missing);
  return missing;
}

int main(int argc, char **argv) {
  const struct misuse_group *const groups[] = {&misuse_errors_group, &misuse_env_group,
                                               &misuse_pareto_group, &misuse_agent_group,
                                               &misuse_job_group};
  int failed = 0;
  size_t g;
  if (argc != 2) {
    fprintf(stderr, "usage: %s LIBMOFB_MAP\n", argv[0]);
    return 2;
  }
  for (g = 0; g < MISUSE_ARRAY_LEN(groups); ++g)
    failed += _cmocka_run_group_tests(groups[g]->name, groups[g]->tests, groups[g]->count,
                                      groups[g]->setup, groups[g]->teardown);
  if (report(argv[1]) != 0) failed += 1;
  return failed == 0 ? 0 : 1;
}
