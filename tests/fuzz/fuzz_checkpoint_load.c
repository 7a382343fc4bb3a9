/*
 * libFuzzer target: mofb_agent_load on arbitrary bytes. The bytes become an in-memory file
 * (memfd, opened by path through /proc/self/fd), so no disk is touched. A checkpoint that loads
 * is queried once, to reach the code that uses what was loaded.
 */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <sys/mman.h>
#include <unistd.h>

#include <mofb.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[64];
  mofb_agent *agent = NULL;
  const int fd = memfd_create("mofb-fuzz-checkpoint", MFD_CLOEXEC);
  if (fd < 0) return 0;
  if (size > 0 && write(fd, data, size) != (ssize_t)size) {
    close(fd);
    return 0;
  }
  snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
  if (mofb_agent_load(&agent, path) == MOFB_OK) {
    mofb_agent_info info = MOFB_AGENT_INFO_INIT;
    if (mofb_agent_get_info(&info, agent) == MOFB_OK && info.obs_dim <= 64 && info.z_dim <= 4096) {
      double obs[64] = {0}, z[4096] = {0};
      int32_t action;
      z[0] = 1.0;
      mofb_agent_act(&action, 1, agent, obs, info.obs_dim, z, info.z_dim);
    }
    mofb_agent_destroy(agent);
  }
  close(fd);
  return 0;
}
