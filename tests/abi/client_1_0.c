/*
 * A client compiled against the 1.0 headers (tests/abi/include-1.0, frozen at the 1.0 release)
 * and run against the library being built: every versioned struct at its 1.0 size, and the
 * whole pipeline (environments, a callback environment, training, a checkpoint, an
 * extraction, the Pareto toolkit). Later releases must keep it passing unchanged.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mofb.h>

#if MOFB_VERSION_NUMBER != 10000
#error "this client must be compiled against the 1.0 headers"
#endif

static int checks = 0;

#define CHECK(cond)                                                                            \
  do {                                                                                         \
    ++checks;                                                                                  \
    if (!(cond)) {                                                                             \
      fprintf(stderr, "%s:%d: check failed: %s (last error: %s)\n", __FILE__, __LINE__, #cond, \
              mofb_last_error());                                                              \
      exit(1);                                                                                 \
    }                                                                                          \
  } while (0)

#define OK(call) CHECK((call) == MOFB_OK)

static int line_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  (void)seed;
  (void)obs_len;
  *(int *)user_data = 0;
  obs_out[0] = 0.0;
  return 0;
}

static int line_step(void *user_data, int32_t action, double *obs_out, size_t obs_len,
                     double *reward_out, size_t reward_len, int32_t *terminated_out,
                     int32_t *truncated_out) {
  int *position = (int *)user_data;
  (void)obs_len;
  (void)reward_len;
  (void)truncated_out;
  *position += action == 0 ? -1 : 1;
  reward_out[0] = *position == -2 ? 1.0 : 0.0;
  reward_out[1] = *position == 2 ? 1.0 : 0.0;
  *terminated_out = *position == -2 || *position == 2;
  obs_out[0] = *position / 2.0;
  return 0;
}

static void line_destroy(void *user_data) { free(user_data); }

static int on_train_progress(const mofb_train_progress *p, void *user_data) {
  /* The library fills its own size: at least the 1.0 size. */
  *(int *)user_data = p->struct_size >= sizeof(mofb_train_progress);
  return 0;
}

static int on_job_progress(const mofb_job_progress *p, void *user_data) {
  *(int *)user_data = p->struct_size >= sizeof(mofb_job_progress);
  return 0;
}

int main(int argc, char **argv) {
  const char *checkpoint = argc > 1 ? argv[1] : "abi_client_1_0.mofb";
  mofb_env_options env_opts = MOFB_ENV_OPTIONS_INIT;
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  mofb_agent_options agent_opts = MOFB_AGENT_OPTIONS_INIT;
  mofb_param_info param = MOFB_PARAM_INFO_INIT;
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  mofb_job_options job_opts = MOFB_JOB_OPTIONS_INIT;
  mofb_job_progress progress = MOFB_JOB_PROGRESS_INIT;
  mofb_job_info job_info = MOFB_JOB_INFO_INIT;
  mofb_front_metrics metrics = MOFB_FRONT_METRICS_INIT;
  mofb_env *env = NULL, *line = NULL;
  mofb_agent *agent = NULL, *loaded = NULL;
  mofb_job *job = NULL;
  double obs[2], reward[2], front[64], hv = 0.0;
  double points[4] = {1.0, 2.0, 2.0, 1.0}, ref[2] = {0.0, 0.0};
  size_t n = 0;
  int32_t terminated = 0, truncated = 0;
  int progress_ok = 0, job_progress_ok = 0;
  int *position = (int *)calloc(1, sizeof *position);

  CHECK(mofb_version() / 10000 == MOFB_VERSION_MAJOR);
  CHECK(mofb_version() >= MOFB_VERSION_NUMBER);

  /* Built-in environment, options at the 1.0 size. */
  env_opts.obs_mode = MOFB_OBS_SCALED;
  OK(mofb_env_options_init(&env_opts, sizeof env_opts));
  env_opts.obs_mode = MOFB_OBS_SCALED;
  OK(mofb_env_create(&env, "dst-convex", &env_opts));
  OK(mofb_env_get_spec(&spec, env));
  CHECK(spec.obs_dim == 2 && spec.num_actions == 4 && spec.reward_dim == 2);
  OK(mofb_env_reset(obs, 2, env, 0));
  OK(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 1));
  CHECK(terminated == 1 && reward[0] > 0.69 && reward[0] < 0.71);
  OK(mofb_env_reference_front(NULL, 0, &n, env, 1.0, NULL, 0, MOFB_FRONT_NONDOMINATED));
  CHECK(n == 10);

  /* A callback environment, spec and callback table at the 1.0 size. */
  spec = (mofb_env_spec)MOFB_ENV_SPEC_INIT;
  spec.obs_dim = 1;
  spec.num_actions = 2;
  spec.reward_dim = 2;
  spec.max_steps = 20;
  callbacks.reset = line_reset;
  callbacks.step = line_step;
  callbacks.destroy = line_destroy;
  OK(mofb_env_create_custom(&line, &spec, &callbacks, position));
  OK(mofb_env_reset(obs, 1, line, 0));

  /* Agent options, hyperparameters, training with progress, info, a checkpoint. */
  OK(mofb_agent_options_init(&agent_opts, sizeof agent_opts));
  agent_opts.encoding = MOFB_ENCODING_RAW;
  agent_opts.z_dim = 8;
  agent_opts.f_hidden = 16;
  agent_opts.b_hidden = 16;
  OK(mofb_agent_create(&agent, env, &agent_opts));
  CHECK(mofb_agent_param_count() > 0);
  OK(mofb_agent_param_info(&param, 0));
  CHECK(param.name != NULL);
  OK(mofb_agent_set_param(agent, "random_steps", 100));
  OK(mofb_agent_train(agent, env, 300, 100, on_train_progress, &progress_ok));
  CHECK(progress_ok);
  OK(mofb_agent_get_info(&info, agent));
  CHECK(info.env_steps == 300 && info.z_dim == 8);
  OK(mofb_agent_save(agent, checkpoint));
  OK(mofb_agent_load(&loaded, checkpoint));
  info = (mofb_agent_info)MOFB_AGENT_INFO_INIT;
  OK(mofb_agent_get_info(&info, loaded));
  CHECK(info.env_steps == 300);

  /* An extraction job: options, progress, info, metrics, fronts at the 1.0 sizes. */
  OK(mofb_job_options_init(&job_opts, sizeof job_opts));
  job_opts.pool_episodes = 4;
  job_opts.gaussian_count = 16;
  OK(mofb_job_create(&job, loaded, env, &job_opts));
  OK(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 5, 0));
  OK(mofb_job_run(job, on_job_progress, &job_progress_ok));
  CHECK(job_progress_ok);
  OK(mofb_job_get_progress(&progress, job));
  CHECK(progress.phase == MOFB_PHASE_DONE);
  OK(mofb_job_get_info(&job_info, job));
  CHECK(job_info.state == MOFB_JOB_SUCCEEDED && job_info.num_weights == 5);
  OK(mofb_job_get_metrics(&metrics, job, MOFB_FRONT_SELECTED));
  CHECK(metrics.has_reference == 1 && metrics.reference_size == 10);
  OK(mofb_job_get_front(front, 64, &n, job, MOFB_FRONT_ARCHIVE));
  CHECK(n >= 1);

  /* The Pareto toolkit. */
  OK(mofb_pareto_hypervolume(&hv, points, 2, 2, ref, 2));
  CHECK(hv == 3.0);

  mofb_job_destroy(job);
  mofb_agent_destroy(loaded);
  mofb_agent_destroy(agent);
  mofb_env_destroy(line);
  mofb_env_destroy(env);
  remove(checkpoint);
  printf("abi client 1.0 against libmofb %s: OK (%d checks)\n", mofb_version_string(), checks);
  return 0;
}
