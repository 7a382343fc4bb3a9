/*
 * Crash safety of checkpoint writes, as a user's process sees it:
 *  - a process that saves checkpoints in a loop is killed with SIGKILL at random moments, many
 *    times; after every kill the checkpoint file must still load, and be one of the versions
 *    that were saved whole;
 *  - a save that hits the file-size limit (RLIMIT_FSIZE, as a full disk would) fails with
 *    MOFB_EIO naming the path and leaves the previous file byte for byte intact.
 * The saving processes are this program re-executed (--saver / --fsize-saver), so that each
 * starts clean rather than from a fork of a process with library threads.
 */
#define _XOPEN_SOURCE 700

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "expect.h"

/* SIGKILLs per run; the sanitizer runs (MOFB_TEST_QUICK), whose processes start several times
 * slower, take 20. */
#define KILLS 100
#define QUICK_KILLS 20

static char self_path[4096];
static char work_dir[] = "/tmp/mofb_crash_XXXXXX";

/* A small agent with stored transitions, so that a checkpoint takes some time to write. */
static void write_checkpoint(const char *path, uint64_t seed) {
  mofb_env *env = NULL;
  mofb_agent *agent = NULL;
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  opts.z_dim = 16;
  opts.f_hidden = 64;
  opts.b_hidden = 64;
  opts.seed = seed;
  expect_ok(mofb_env_create(&env, "dst-convex", NULL));
  expect_ok(mofb_agent_create(&agent, env, &opts));
  expect_ok(mofb_agent_set_param(agent, "random_steps", 3000));
  expect_ok(mofb_agent_train(agent, env, 3000, 0, NULL, NULL)); /* collection only */
  expect_ok(mofb_agent_save(agent, path));
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static uint64_t seed_of(const char *path, mofb_status *status) {
  mofb_agent *agent = NULL;
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  *status = mofb_agent_load(&agent, path);
  if (*status != MOFB_OK) return 0;
  *status = mofb_agent_get_info(&info, agent);
  mofb_agent_destroy(agent);
  return info.seed;
}

/* --saver TARGET A B: saves the agents of checkpoints A and B to TARGET in turn, forever,
 * writing one byte to stdout after the first save. */
static int run_saver(const char *target, const char *a, const char *b) {
  mofb_agent *agents[2] = {NULL, NULL};
  unsigned long i;
  if (mofb_agent_load(&agents[0], a) != MOFB_OK || mofb_agent_load(&agents[1], b) != MOFB_OK) {
    fprintf(stderr, "saver: %s\n", mofb_last_error());
    return 2;
  }
  for (i = 0;; ++i) {
    if (mofb_agent_save(agents[i % 2], target) != MOFB_OK) {
      fprintf(stderr, "saver: %s\n", mofb_last_error());
      return 3;
    }
    if (i == 0 && (write(STDOUT_FILENO, "r", 1) != 1)) return 4;
  }
}

/* --fsize-saver TARGET SOURCE LIMIT: with RLIMIT_FSIZE = LIMIT bytes, saving SOURCE's agent to
 * TARGET must fail with MOFB_EIO naming TARGET. Exit status 0 if it does. */
static int run_fsize_saver(const char *target, const char *source, const char *limit) {
  mofb_agent *agent = NULL;
  struct rlimit rl;
  mofb_status status;
  if (mofb_agent_load(&agent, source) != MOFB_OK) return 2;
  signal(SIGXFSZ, SIG_IGN); /* get EFBIG from write() instead of a signal */
  rl.rlim_cur = rl.rlim_max = (rlim_t)strtoul(limit, NULL, 10);
  if (setrlimit(RLIMIT_FSIZE, &rl) != 0) return 3;
  status = mofb_agent_save(agent, target);
  printf("save under RLIMIT_FSIZE=%s: %s: %s\n", limit, mofb_status_str(status), mofb_last_error());
  mofb_agent_destroy(agent);
  return status == MOFB_EIO && strstr(mofb_last_error(), target) != NULL ? 0 : 1;
}

static void path_in_work(char *out, size_t size, const char *name) {
  snprintf(out, size, "%s/%s", work_dir, name);
}

static unsigned count_temporaries(void) {
  DIR *d = opendir(work_dir);
  struct dirent *e;
  unsigned n = 0;
  assert_non_null(d);
  while ((e = readdir(d)) != NULL) n += strstr(e->d_name, ".tmp.") != NULL;
  closedir(d);
  return n;
}

static void test_sigkill_during_saves_never_corrupts_the_checkpoint(void **state) {
  char target[512], a[512], b[512];
  unsigned kills, left, versions[3] = {0, 0, 0};
  const unsigned num_kills = getenv("MOFB_TEST_QUICK") != NULL ? QUICK_KILLS : KILLS;
  mofb_status status;
  (void)state;
  path_in_work(target, sizeof target, "agent.mofb");
  path_in_work(a, sizeof a, "a.mofb");
  path_in_work(b, sizeof b, "b.mofb");
  write_checkpoint(a, 101);
  write_checkpoint(b, 202);
  write_checkpoint(target, 7); /* the version before any kill */
  srand(12345);
  for (kills = 0; kills < num_kills; ++kills) {
    int ready[2], child_status = 0;
    char byte;
    pid_t pid;
    struct timespec pause;
    uint64_t seed;
    assert_int_equal(pipe(ready), 0);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
      dup2(ready[1], STDOUT_FILENO);
      close(ready[0]);
      execl(self_path, self_path, "--saver", target, a, b, (char *)NULL);
      _exit(127);
    }
    close(ready[1]);
    assert_int_equal(read(ready[0], &byte, 1), 1); /* one save done: now saving in a loop */
    close(ready[0]);
    pause.tv_sec = 0;
    pause.tv_nsec = (long)(rand() % 20000) * 1000L; /* 0 to 20 ms: any point of a save */
    nanosleep(&pause, NULL);
    assert_int_equal(kill(pid, SIGKILL), 0);
    assert_int_equal(waitpid(pid, &child_status, 0), pid);
    assert_true(WIFSIGNALED(child_status) && WTERMSIG(child_status) == SIGKILL);
    seed = seed_of(target, &status);
    if (status != MOFB_OK)
      fail_msg("after kill %u the checkpoint does not load: %s", kills, mofb_last_error());
    assert_true(seed == 7 || seed == 101 || seed == 202);
    versions[seed == 7 ? 0 : seed == 101 ? 1 : 2] += 1;
  }
  left = count_temporaries();
  /* The next save removes what killed writers left behind. */
  write_checkpoint(target, 7);
  printf(
      "crash safety: %u SIGKILLs during saves; the checkpoint loaded every time "
      "(%u x agent 101, %u x agent 202, %u x the version before); %u temporary file(s) of "
      "killed writers, removed by the next save\n",
      kills, versions[1], versions[2], versions[0], left);
  assert_true(versions[1] + versions[2] > 0);
  assert_true(left <= 1); /* each save removes those of earlier killed writers */
  assert_int_equal(count_temporaries(), 0);
}

static void test_full_disk_keeps_the_old_checkpoint(void **state) {
  char target[512], source[512], command_limit[32];
  FILE *f;
  long before_size, after_size;
  char *before, *after;
  int child_status = 0;
  pid_t pid;
  mofb_status status;
  (void)state;
  path_in_work(target, sizeof target, "full.mofb");
  path_in_work(source, sizeof source, "source.mofb");
  write_checkpoint(source, 101);
  write_checkpoint(target, 7);
  f = fopen(target, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  before_size = ftell(f);
  rewind(f);
  before = malloc((size_t)before_size);
  assert_int_equal(fread(before, 1, (size_t)before_size, f), (size_t)before_size);
  fclose(f);
  snprintf(command_limit, sizeof command_limit, "%ld", before_size / 4);
  pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    execl(self_path, self_path, "--fsize-saver", target, source, command_limit, (char *)NULL);
    _exit(127);
  }
  assert_int_equal(waitpid(pid, &child_status, 0), pid);
  assert_true(WIFEXITED(child_status));
  assert_int_equal(WEXITSTATUS(child_status), 0);
  f = fopen(target, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  after_size = ftell(f);
  rewind(f);
  assert_int_equal(after_size, before_size);
  after = malloc((size_t)after_size);
  assert_int_equal(fread(after, 1, (size_t)after_size, f), (size_t)after_size);
  fclose(f);
  assert_memory_equal(before, after, (size_t)before_size);
  assert_int_equal(seed_of(target, &status), 7);
  assert_int_equal(status, MOFB_OK);
  assert_int_equal(count_temporaries(), 0); /* the failed writer removed its temporary */
  free(before);
  free(after);
}

static int remove_work_dir(void **state) {
  DIR *d = opendir(work_dir);
  struct dirent *e;
  char path[1024];
  (void)state;
  if (d == NULL) return 0;
  while ((e = readdir(d)) != NULL) {
    if (e->d_name[0] == '.') continue;
    snprintf(path, sizeof path, "%s/%s", work_dir, e->d_name);
    unlink(path);
  }
  closedir(d);
  rmdir(work_dir);
  return 0;
}

int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_full_disk_keeps_the_old_checkpoint),
      cmocka_unit_test(test_sigkill_during_saves_never_corrupts_the_checkpoint),
  };
  if (argc == 5 && strcmp(argv[1], "--saver") == 0) return run_saver(argv[2], argv[3], argv[4]);
  if (argc == 5 && strcmp(argv[1], "--fsize-saver") == 0) {
    return run_fsize_saver(argv[2], argv[3], argv[4]);
  }
  if (realpath(argv[0], self_path) == NULL) return 1;
  if (mkdtemp(work_dir) == NULL) return 1;
  return cmocka_run_group_tests(tests, NULL, remove_work_dir);
}
