// Tests of the MuJoCo tasks against the reference facts (Gymnasium's hopper.xml,
// half_cheetah.xml, hopper_v4.py, half_cheetah_v4.py, mujoco_env.py; MO-Gymnasium's
// hopper_v4.py, half_cheetah_v4.py) and against what each task's mjData says.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "half_cheetah.h"
#include "hopper.h"
#include "model_loading.h"
#include "mujoco_task.h"
#include "random.h"

namespace mofb::mujoco {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

// What one episode produced, step by step.
struct Episode {
  std::vector<double> reset_obs;
  std::vector<std::vector<double>> obs, rewards, features;
  bool terminated = false;
  std::size_t length() const { return rewards.size(); }
};

using Policy = std::function<void(std::size_t step, double* action)>;

Policy zero_policy() {
  return [](std::size_t, double*) {};
}

// Uniform actions in [-1, 1] drawn from their own seed.
Policy random_policy(std::uint64_t seed, std::size_t action_dim) {
  auto random = std::make_shared<SplitMix64>(seed);
  return [random, action_dim](std::size_t, double* action) {
    for (std::size_t i = 0; i < action_dim; ++i) action[i] = random->uniform(-1.0, 1.0);
  };
}

Episode run_episode(Task& task, std::uint64_t seed, const Policy& policy,
                    std::size_t max_steps = 1000) {
  const TaskInfo& info = task.info();
  Episode episode;
  episode.reset_obs.resize(info.obs_dim);
  task.reset(seed, episode.reset_obs.data());
  std::vector<double> action(info.action_dim);
  for (std::size_t t = 0; t < max_steps && !episode.terminated; ++t) {
    std::fill(action.begin(), action.end(), 0.0);
    policy(t, action.data());
    std::vector<double> obs(info.obs_dim), reward(info.reward_dim),
        features(info.feature_names.size());
    episode.terminated =
        task.step(action.data(), obs.data(), reward.data(), features.data()).terminated;
    episode.obs.push_back(obs);
    episode.rewards.push_back(reward);
    episode.features.push_back(features);
  }
  return episode;
}

// morl-baselines' evaluation: the γ = 0.99 discounted return of each objective.
std::vector<double> discounted_return(const Episode& episode, double gamma = 0.99) {
  std::vector<double> sum(episode.rewards.front().size(), 0.0);
  double discount = 1.0;
  for (const std::vector<double>& reward : episode.rewards) {
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += discount * reward[i];
    discount *= gamma;
  }
  return sum;
}

// The hypervolume of one point in two objectives: the rectangle it dominates above `reference`.
double hypervolume_of_point(const std::vector<double>& point, const std::vector<double>& ref) {
  return std::max(0.0, point[0] - ref[0]) * std::max(0.0, point[1] - ref[1]);
}

// Capsule mass at MuJoCo's default density 1000: a cylinder of length 2·half_length and two
// hemispheres.
double capsule_mass(double radius, double half_length) {
  return 1000.0 *
         (kPi * radius * radius * 2.0 * half_length + 4.0 / 3.0 * kPi * radius * radius * radius);
}

int joint_id(const mjModel& m, const char* name) {
  const int id = mj_name2id(&m, mjOBJ_JOINT, name);
  EXPECT_GE(id, 0) << name;
  return id;
}

int geom_id(const mjModel& m, const char* name) {
  const int id = mj_name2id(&m, mjOBJ_GEOM, name);
  EXPECT_GE(id, 0) << name;
  return id;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool bitwise_equal(const Episode& a, const Episode& b) {
  if (!bitwise_equal(a.reset_obs, b.reset_obs) || a.length() != b.length() ||
      a.terminated != b.terminated) {
    return false;
  }
  for (std::size_t t = 0; t < a.length(); ++t) {
    if (!bitwise_equal(a.obs[t], b.obs[t]) || !bitwise_equal(a.rewards[t], b.rewards[t]) ||
        !bitwise_equal(a.features[t], b.features[t])) {
      return false;
    }
  }
  return true;
}

// ----------------------------------------------------------------------------------------------
// The registry.

TEST(Registry, ListsBothTasksInOrder) {
  EXPECT_EQ(task_ids(), (std::vector<std::string>{"mo-hopper-2d-v4", "mo-halfcheetah-v4"}));
  for (const std::string& id : task_ids()) EXPECT_EQ(make_task(id)->info().id, id);
}

TEST(Registry, RejectsAnUnknownId) {
  EXPECT_THROW(make_task("mo-walker2d-v4"), std::invalid_argument);
  EXPECT_THROW(make_task(""), std::invalid_argument);
}

TEST(Registry, ReportsMujocosLoadError) {
  const models::EmbeddedModel broken = {
      "broken.xml", "<mujoco><worldbody><geom type=\"no_such_type\"/></worldbody></mujoco>"};
  try {
    load_model(broken);
    FAIL() << "a broken model loaded";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("broken.xml"), std::string::npos) << message;
    // MuJoCo's own text follows the file name.
    EXPECT_GT(message.size(), std::string("MuJoCo could not load broken.xml: ").size()) << message;
    std::printf("load error: %s\n", message.c_str());
  }
}

// ----------------------------------------------------------------------------------------------
// Model facts: models/*.xml against the reference XMLs.

TEST(HopperModel, MatchesGymnasiumsHopperXml) {
  const std::unique_ptr<HopperTask> task = make_hopper_task();
  const mjModel& m = task->simulation().model();
  EXPECT_EQ(m.nq, 6);
  EXPECT_EQ(m.nv, 6);
  EXPECT_EQ(m.nu, 3);
  EXPECT_EQ(m.nbody, 5);
  EXPECT_EQ(m.opt.timestep, 0.002);
  EXPECT_EQ(m.opt.integrator, mjINT_RK4);
  EXPECT_EQ(task->dt(), 0.008);
  EXPECT_EQ(m.opt.gravity[2], -9.81);
  EXPECT_EQ(m.qpos0[1], 1.25);  // rootz ref

  // Joints: planar root, then three hinges about -y with armature 1 and damping 1.
  const int types[] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE,
                       mjJNT_HINGE, mjJNT_HINGE, mjJNT_HINGE};
  const double axes[][3] = {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, -1, 0}, {0, -1, 0}, {0, -1, 0}};
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(m.jnt_type[j], types[j]) << j;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.jnt_axis[3 * j + k], axes[j][k]) << j;
    EXPECT_EQ(m.jnt_limited[j], j >= 3) << j;
    EXPECT_EQ(m.dof_armature[j], j >= 3 ? 1.0 : 0.0) << j;
    EXPECT_EQ(m.dof_damping[j], j >= 3 ? 1.0 : 0.0) << j;
    EXPECT_EQ(m.jnt_stiffness[j], 0.0) << j;
  }
  const int thigh = joint_id(m, "thigh_joint"), leg = joint_id(m, "leg_joint"),
            foot = joint_id(m, "foot_joint");
  EXPECT_NEAR(m.jnt_range[2 * thigh], -150 * kDegree, 1e-12);
  EXPECT_EQ(m.jnt_range[2 * thigh + 1], 0.0);
  EXPECT_NEAR(m.jnt_range[2 * leg], -150 * kDegree, 1e-12);
  EXPECT_EQ(m.jnt_range[2 * leg + 1], 0.0);
  EXPECT_NEAR(m.jnt_range[2 * foot], -45 * kDegree, 1e-12);
  EXPECT_NEAR(m.jnt_range[2 * foot + 1], 45 * kDegree, 1e-12);

  // Actuators: torque motors on the three hinges, gear 200, control in [-1, 1].
  const int driven[] = {thigh, leg, foot};
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(m.actuator_trntype[a], mjTRN_JOINT);
    EXPECT_EQ(m.actuator_trnid[2 * a], driven[a]);
    EXPECT_EQ(m.actuator_gear[6 * a], 200.0);
    for (int k = 1; k < 6; ++k) EXPECT_EQ(m.actuator_gear[6 * a + k], 0.0);
    EXPECT_EQ(m.actuator_ctrllimited[a], 1);
    EXPECT_EQ(m.actuator_ctrlrange[2 * a], -1.0);
    EXPECT_EQ(m.actuator_ctrlrange[2 * a + 1], 1.0);
    EXPECT_EQ(m.actuator_gainprm[mjNGAIN * a], 1.0);
    EXPECT_EQ(m.actuator_biastype[a], mjBIAS_NONE);
  }

  // Masses from the capsules at density 1000 (sizes from the reference's fromto and size).
  EXPECT_NEAR(m.body_mass[1], capsule_mass(0.05, 0.2), 1e-9);    // torso 1.45 .. 1.05
  EXPECT_NEAR(m.body_mass[2], capsule_mass(0.05, 0.225), 1e-9);  // thigh 1.05 .. 0.6
  EXPECT_NEAR(m.body_mass[3], capsule_mass(0.04, 0.25), 1e-9);   // leg 0.6 .. 0.1
  EXPECT_NEAR(m.body_mass[4], capsule_mass(0.06, 0.195), 1e-9);  // foot x -0.13 .. 0.26

  // Contacts: condim 1 on the body, 3 on the floor; margin 1 mm; solimp .8 .8 .01.
  const int floor = geom_id(m, "floor");
  EXPECT_EQ(m.geom_type[floor], mjGEOM_PLANE);
  EXPECT_EQ(m.geom_condim[floor], 3);
  EXPECT_EQ(m.geom_friction[3 * floor], 1.0);
  const char* body_geoms[] = {"torso_geom", "thigh_geom", "leg_geom", "foot_geom"};
  const double sliding_friction[] = {0.9, 0.9, 0.9, 2.0};
  for (int i = 0; i < 4; ++i) {
    const int g = geom_id(m, body_geoms[i]);
    EXPECT_EQ(m.geom_type[g], mjGEOM_CAPSULE) << body_geoms[i];
    EXPECT_EQ(m.geom_condim[g], 1) << body_geoms[i];
    EXPECT_EQ(m.geom_friction[3 * g], sliding_friction[i]) << body_geoms[i];
    EXPECT_EQ(m.geom_friction[3 * g + 1], 0.005) << body_geoms[i];
    EXPECT_EQ(m.geom_friction[3 * g + 2], 0.0001) << body_geoms[i];
  }
  for (int g = 0; g < m.ngeom; ++g) {
    EXPECT_EQ(m.geom_contype[g], 1);
    EXPECT_EQ(m.geom_conaffinity[g], 1);
    EXPECT_EQ(m.geom_margin[g], 0.001);
    EXPECT_EQ(m.geom_solimp[mjNIMP * g], 0.8);
    EXPECT_EQ(m.geom_solimp[mjNIMP * g + 1], 0.8);
    EXPECT_EQ(m.geom_solimp[mjNIMP * g + 2], 0.01);
    EXPECT_EQ(m.geom_solref[mjNREF * g], 0.02);
    EXPECT_EQ(m.geom_solref[mjNREF * g + 1], 1.0);
  }

  // World positions at the reference pose, as the reference states them (global coordinates).
  mjData* d = mj_makeData(&m);
  mj_forward(&m, d);
  const double anchors[][3] = {{0, 0, 1.05}, {0, 0, 0.6}, {0, 0, 0.1}};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d->xanchor[3 * driven[i] + k], anchors[i][k], 1e-12);
  }
  EXPECT_NEAR(d->xanchor[3 * joint_id(m, "rooty") + 2], 1.25, 1e-12);
  const double geom_centres[][3] = {{0, 0, 1.25}, {0, 0, 0.825}, {0, 0, 0.35}, {0.065, 0, 0.1}};
  for (int i = 0; i < 4; ++i) {
    const int g = geom_id(m, body_geoms[i]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d->geom_xpos[3 * g + k], geom_centres[i][k], 1e-12);
  }
  mj_deleteData(d);
}

TEST(HalfCheetahModel, MatchesGymnasiumsHalfCheetahXml) {
  const std::unique_ptr<HalfCheetahTask> task = make_half_cheetah_task();
  const mjModel& m = task->simulation().model();
  EXPECT_EQ(m.nq, 9);
  EXPECT_EQ(m.nv, 9);
  EXPECT_EQ(m.nu, 6);
  EXPECT_EQ(m.nbody, 8);
  EXPECT_EQ(m.opt.timestep, 0.01);
  EXPECT_EQ(m.opt.integrator, mjINT_EULER);
  EXPECT_DOUBLE_EQ(task->dt(), 0.05);
  EXPECT_EQ(m.opt.gravity[2], -9.81);
  for (int i = 0; i < m.nq; ++i) EXPECT_EQ(m.qpos0[i], 0.0) << i;

  double total_mass = 0.0;
  for (int b = 0; b < m.nbody; ++b) total_mass += m.body_mass[b];
  EXPECT_NEAR(total_mass, 14.0, 1e-12);  // settotalmass="14"

  // Leg joints in qpos order: range, damping, stiffness; armature 0.1 and soft limits for all.
  const char* names[] = {"bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"};
  const double ranges[][2] = {{-0.52, 1.05}, {-0.785, 0.785}, {-0.4, 0.785},
                              {-1.0, 0.7},   {-1.2, 0.87},    {-0.5, 0.5}};
  const double damping[] = {6, 4.5, 3, 4.5, 3, 1.5};
  const double stiffness[] = {240, 180, 120, 180, 120, 60};
  const double gears[] = {120, 90, 60, 120, 60, 30};
  for (int i = 0; i < 6; ++i) {
    const int j = joint_id(m, names[i]);
    EXPECT_EQ(j, 3 + i) << names[i];
    EXPECT_EQ(m.jnt_type[j], mjJNT_HINGE) << names[i];
    EXPECT_EQ(m.jnt_axis[3 * j + 1], 1.0) << names[i];
    EXPECT_EQ(m.jnt_limited[j], 1) << names[i];
    EXPECT_EQ(m.jnt_range[2 * j], ranges[i][0]) << names[i];
    EXPECT_EQ(m.jnt_range[2 * j + 1], ranges[i][1]) << names[i];
    EXPECT_EQ(m.dof_damping[j], damping[i]) << names[i];
    EXPECT_EQ(m.jnt_stiffness[j], stiffness[i]) << names[i];
    EXPECT_EQ(m.dof_armature[j], 0.1) << names[i];
    EXPECT_EQ(m.jnt_solimp[mjNIMP * j], 0.0) << names[i];
    EXPECT_EQ(m.jnt_solimp[mjNIMP * j + 1], 0.8) << names[i];
    EXPECT_EQ(m.jnt_solimp[mjNIMP * j + 2], 0.03) << names[i];
    EXPECT_EQ(m.jnt_solref[mjNREF * j], 0.02) << names[i];

    EXPECT_EQ(m.actuator_trnid[2 * i], j) << names[i];
    EXPECT_EQ(m.actuator_gear[6 * i], gears[i]) << names[i];
    EXPECT_EQ(m.actuator_ctrllimited[i], 1) << names[i];
    EXPECT_EQ(m.actuator_ctrlrange[2 * i], -1.0) << names[i];
    EXPECT_EQ(m.actuator_ctrlrange[2 * i + 1], 1.0) << names[i];
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(m.jnt_limited[j], 0) << j;
    EXPECT_EQ(m.dof_damping[j], 0.0) << j;
    EXPECT_EQ(m.dof_armature[j], 0.0) << j;
    EXPECT_EQ(m.jnt_stiffness[j], 0.0) << j;
  }

  // Contacts: the parts touch only the floor; friction .4 .1 .1 and solimp 0 .8 .01 everywhere.
  const int floor = geom_id(m, "floor");
  for (int g = 0; g < m.ngeom; ++g) {
    EXPECT_EQ(m.geom_contype[g], 1) << g;
    EXPECT_EQ(m.geom_conaffinity[g], g == floor ? 1 : 0) << g;
    EXPECT_EQ(m.geom_condim[g], 3) << g;
    EXPECT_EQ(m.geom_friction[3 * g], 0.4) << g;
    EXPECT_EQ(m.geom_friction[3 * g + 1], 0.1) << g;
    EXPECT_EQ(m.geom_friction[3 * g + 2], 0.1) << g;
    EXPECT_EQ(m.geom_solimp[mjNIMP * g], 0.0) << g;
    EXPECT_EQ(m.geom_solimp[mjNIMP * g + 1], 0.8) << g;
    EXPECT_EQ(m.geom_solimp[mjNIMP * g + 2], 0.01) << g;
    if (g != floor) {
      EXPECT_EQ(m.geom_size[3 * g], 0.046) << g;
    }
  }
  EXPECT_EQ(m.geom_size[3 * geom_id(m, "head") + 1], 0.15);
  EXPECT_EQ(m.geom_size[3 * geom_id(m, "torso") + 1], 0.5);  // fromto -.5 .. .5
}

TEST(TaskInfo, DeclaresSpacesObjectivesAndReferences) {
  const std::unique_ptr<Task> hopper = make_task("mo-hopper-2d-v4");
  const TaskInfo& h = hopper->info();
  EXPECT_EQ(h.obs_dim, 11u);
  EXPECT_EQ(h.action_dim, 3u);
  EXPECT_EQ(h.action_low, std::vector<double>(3, -1.0));
  EXPECT_EQ(h.action_high, std::vector<double>(3, 1.0));
  EXPECT_EQ(h.reward_dim, 2u);
  EXPECT_EQ(h.objective_names, (std::vector<std::string>{"velocity", "height"}));
  EXPECT_EQ(h.feature_names, std::vector<std::string>{"x_velocity"});
  EXPECT_EQ(h.max_steps, 1000u);
  EXPECT_EQ(h.hypervolume_reference, (std::vector<double>{-100.0, -100.0}));

  const std::unique_ptr<Task> cheetah = make_task("mo-halfcheetah-v4");
  const TaskInfo& c = cheetah->info();
  EXPECT_EQ(c.obs_dim, 17u);
  EXPECT_EQ(c.action_dim, 6u);
  EXPECT_EQ(c.action_low, std::vector<double>(6, -1.0));
  EXPECT_EQ(c.action_high, std::vector<double>(6, 1.0));
  EXPECT_EQ(c.reward_dim, 2u);
  EXPECT_EQ(c.objective_names, (std::vector<std::string>{"velocity", "energy"}));
  EXPECT_EQ(c.feature_names, std::vector<std::string>{"x_velocity"});
  EXPECT_EQ(c.max_steps, 1000u);
  EXPECT_EQ(c.hypervolume_reference, (std::vector<double>{-100.0, -100.0}));
}

// ----------------------------------------------------------------------------------------------
// Reset noise.

TEST(HopperReset, AddsUniformNoiseOfScaleFiveThousandths) {
  const std::unique_ptr<HopperTask> task = make_hopper_task();
  const mjModel& m = task->simulation().model();
  const mjData& d = task->simulation().data();
  std::vector<double> obs(11);
  double largest = 0.0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed, obs.data());
    for (int i = 0; i < m.nq; ++i) {
      const double noise = d.qpos[i] - m.qpos0[i];
      EXPECT_LE(std::abs(noise), 0.005) << "seed " << seed << " qpos " << i;
      largest = std::max(largest, std::abs(noise));
    }
    for (int i = 0; i < m.nv; ++i) {
      EXPECT_LE(std::abs(d.qvel[i]), 0.005) << "seed " << seed << " qvel " << i;
      largest = std::max(largest, std::abs(d.qvel[i]));
    }
    // The observation is the new state: qpos[1:] then qvel; time and controls start at zero.
    for (int i = 1; i < m.nq; ++i) EXPECT_EQ(obs[i - 1], d.qpos[i]);
    for (int i = 0; i < m.nv; ++i) EXPECT_EQ(obs[m.nq - 1 + i], d.qvel[i]);
    EXPECT_EQ(d.time, 0.0);
  }
  EXPECT_GT(largest, 0.0049);  // the full scale is used
}

TEST(HalfCheetahReset, AddsUniformPositionAndGaussianVelocityNoise) {
  const std::unique_ptr<HalfCheetahTask> task = make_half_cheetah_task();
  const mjModel& m = task->simulation().model();
  const mjData& d = task->simulation().data();
  std::vector<double> obs(17);
  double largest_position = 0.0, sum_squares = 0.0, largest_velocity = 0.0;
  int velocities = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed, obs.data());
    for (int i = 0; i < m.nq; ++i) {
      EXPECT_LE(std::abs(d.qpos[i]), 0.1) << "seed " << seed << " qpos " << i;
      largest_position = std::max(largest_position, std::abs(d.qpos[i]));
    }
    for (int i = 0; i < m.nv; ++i) {
      sum_squares += d.qvel[i] * d.qvel[i];
      largest_velocity = std::max(largest_velocity, std::abs(d.qvel[i]));
      ++velocities;
    }
    for (int i = 1; i < m.nq; ++i) EXPECT_EQ(obs[i - 1], d.qpos[i]);
    for (int i = 0; i < m.nv; ++i) EXPECT_EQ(obs[m.nq - 1 + i], d.qvel[i]);
  }
  EXPECT_GT(largest_position, 0.099);
  // 1800 draws of 0.1·N(0, 1): the sample deviation is within 4 standard errors of 0.1, and
  // some draws exceed 0.1 (they would not if the noise were uniform on ±0.1).
  const double deviation = std::sqrt(sum_squares / velocities);
  EXPECT_NEAR(deviation, 0.1, 0.007);
  EXPECT_GT(largest_velocity, 0.25);
}

TEST(Reset, IsDeterministicBySeed) {
  for (const std::string& id : task_ids()) {
    const std::unique_ptr<Task> a = make_task(id), b = make_task(id);
    const std::size_t n = a->info().obs_dim;
    std::vector<double> obs_a(n), obs_b(n), obs_other(n);
    for (std::uint64_t seed : {0ULL, 1ULL, 42ULL, 0xFFFFFFFFFFFFFFFFULL}) {
      a->reset(seed, obs_a.data());
      b->reset(seed, obs_b.data());
      EXPECT_TRUE(bitwise_equal(obs_a, obs_b)) << id << " seed " << seed;
      b->reset(seed + 1, obs_other.data());
      for (std::size_t i = 0; i < n; ++i) EXPECT_NE(obs_a[i], obs_other[i]) << id << " " << i;
    }
  }
}

// ----------------------------------------------------------------------------------------------
// Stepping: the task against MuJoCo driven by hand, and the reward formulas against mjData.

// The task's step is Gymnasium's do_simulation: ctrl = action, frame_skip mj_step calls, then
// mj_rnePostConstraint. A copy of the state stepped by hand must agree bit for bit.
template <class ConcreteTask>
void expect_step_is_do_simulation(ConcreteTask& task, int frame_skip) {
  const mjModel& m = task.simulation().model();
  const mjData& d = task.simulation().data();
  std::vector<double> obs(task.info().obs_dim), reward(2), features(1), action(m.nu);
  task.reset(3, obs.data());
  mjData* copy = mj_makeData(&m);
  mj_copyData(copy, &m, &d);
  SplitMix64 random(11);
  for (int t = 0; t < 50; ++t) {
    for (double& a : action) a = random.uniform(-1.0, 1.0);
    task.step(action.data(), obs.data(), reward.data(), features.data());
    std::copy(action.begin(), action.end(), copy->ctrl);
    for (int k = 0; k < frame_skip; ++k) mj_step(&m, copy);
    mj_rnePostConstraint(&m, copy);
    ASSERT_EQ(std::memcmp(d.qpos, copy->qpos, m.nq * sizeof(mjtNum)), 0) << "step " << t;
    ASSERT_EQ(std::memcmp(d.qvel, copy->qvel, m.nv * sizeof(mjtNum)), 0) << "step " << t;
    ASSERT_EQ(std::memcmp(d.cacc, copy->cacc, 6 * m.nbody * sizeof(mjtNum)), 0) << "step " << t;
    ASSERT_EQ(d.time, copy->time);
  }
  EXPECT_NEAR(d.time, 50 * frame_skip * m.opt.timestep, 1e-9);
  // mj_rnePostConstraint ran: the bodies' accelerations include gravity's.
  EXPECT_NE(d.cacc[6 + 5], 0.0);
  mj_deleteData(copy);
}

TEST(HopperStep, IsGymnasiumsDoSimulation) {
  const std::unique_ptr<HopperTask> task = make_hopper_task();
  expect_step_is_do_simulation(*task, 4);
}

TEST(HalfCheetahStep, IsGymnasiumsDoSimulation) {
  const std::unique_ptr<HalfCheetahTask> task = make_half_cheetah_task();
  expect_step_is_do_simulation(*task, 5);
}

// HopperEnv.is_healthy, written out again from its source.
bool hopper_healthy(const mjData& d) {
  for (int i = 2; i < 6; ++i) {
    if (!(std::abs(d.qpos[i]) < 100.0)) return false;
  }
  for (int i = 0; i < 6; ++i) {
    if (!(std::abs(d.qvel[i]) < 100.0)) return false;
  }
  return d.qpos[1] > 0.7 && std::abs(d.qpos[2]) < 0.2;
}

// Runs episodes with `policy` and checks every step's outputs against mjData: returns how many
// observations had a clipped velocity.
int check_hopper_steps(HopperTask& task, std::uint64_t seed, const Policy& policy) {
  const mjData& d = task.simulation().data();
  std::vector<double> obs(11), reward(2), features(1), action(3);
  task.reset(seed, obs.data());
  int clipped = 0;
  for (std::size_t t = 0; t < 1000; ++t) {
    std::fill(action.begin(), action.end(), 0.0);
    policy(t, action.data());
    const double x_before = d.qpos[0];
    const bool terminated =
        task.step(action.data(), obs.data(), reward.data(), features.data()).terminated;
    const double x_velocity = (d.qpos[0] - x_before) / 0.008;
    const double energy = action[0] * action[0] + action[1] * action[1] + action[2] * action[2];
    // MOHopperEnv (cost_objective=False): [x_velocity, 10 (z - 1.25)] - 1e-3 energy + 1.
    EXPECT_DOUBLE_EQ(reward[0], x_velocity - 1e-3 * energy + 1.0) << "step " << t;
    EXPECT_DOUBLE_EQ(reward[1], 10.0 * (d.qpos[1] - 1.25) - 1e-3 * energy + 1.0) << "step " << t;
    EXPECT_DOUBLE_EQ(features[0], x_velocity) << "step " << t;
    EXPECT_EQ(terminated, !hopper_healthy(d)) << "step " << t;
    for (int i = 0; i < 5; ++i) EXPECT_EQ(obs[i], d.qpos[i + 1]) << "step " << t;
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(obs[5 + i], std::min(10.0, std::max(-10.0, d.qvel[i]))) << "step " << t;
      clipped += std::abs(d.qvel[i]) > 10.0;
    }
    if (terminated) break;
  }
  return clipped;
}

TEST(HopperStep, RewardsFeaturesObservationAndTerminationMatchMjData) {
  const std::unique_ptr<HopperTask> task = make_hopper_task();
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    check_hopper_steps(*task, seed, random_policy(100 + seed, 3));
    check_hopper_steps(*task, seed, zero_policy());
  }
}

TEST(HopperStep, ClipsObservedVelocitiesAtTen) {
  // Full torque on the foot alone spins it past 10 rad/s within ten steps and the hopper
  // stays up for about a hundred steps.
  const std::unique_ptr<HopperTask> task = make_hopper_task();
  const int clipped =
      check_hopper_steps(*task, 0, [](std::size_t, double* action) { action[2] = 1.0; });
  EXPECT_GT(clipped, 0);
}

TEST(HalfCheetahStep, RewardsFeaturesAndObservationMatchMjData) {
  const std::unique_ptr<HalfCheetahTask> task = make_half_cheetah_task();
  const mjData& d = task->simulation().data();
  std::vector<double> obs(17), reward(2), features(1), action(6);
  task->reset(5, obs.data());
  SplitMix64 random(6);
  for (int t = 0; t < 1000; ++t) {
    double energy = 0.0;
    for (double& a : action) {
      a = random.uniform(-1.0, 1.0);
      energy += a * a;
    }
    const double x_before = d.qpos[0];
    EXPECT_FALSE(task->step(action.data(), obs.data(), reward.data(), features.data()).terminated);
    const double x_velocity = (d.qpos[0] - x_before) / (0.01 * 5);
    // MOHalfCheehtahEnv: [reward_run, reward_ctrl] = [x_velocity, -0.1 energy].
    EXPECT_DOUBLE_EQ(reward[0], x_velocity) << "step " << t;
    EXPECT_DOUBLE_EQ(reward[1], -0.1 * energy) << "step " << t;
    EXPECT_DOUBLE_EQ(features[0], x_velocity) << "step " << t;
    for (int i = 0; i < 8; ++i) EXPECT_EQ(obs[i], d.qpos[i + 1]) << "step " << t;
    for (int i = 0; i < 9; ++i) EXPECT_EQ(obs[8 + i], d.qvel[i]) << "step " << t;
  }
}

// ----------------------------------------------------------------------------------------------
// The control floor of CONTINUOUS.md ("Control floor, measured"): zero actions, discounted
// returns (γ 0.99), hypervolume w.r.t. (-100, -100). Reference: hopper episodes of 148 steps
// and HV 25.1k; halfcheetah HV 10.0k. Both depend on the reset noise, which is not numpy's
// here, so they are compared over many seeds: 1000 seeds gave a mean hopper length of 149.8
// (5 %..95 %: 116..197 steps) and HV 25.5k (per-episode deviation 1.45k), halfcheetah 9.97k.

TEST(ControlFloor, ZeroActionHopperFallsAndMatchesTheMeasuredFloor) {
  const std::unique_ptr<HopperTask> task = make_hopper_task();
  const int episodes = 50;
  double total_length = 0.0;
  std::vector<double> mean_return(2, 0.0);
  for (int seed = 0; seed < episodes; ++seed) {
    const Episode episode = run_episode(*task, seed, zero_policy());
    // It tips over: unhealthy at the end, healthy before (no earlier terminated flag).
    ASSERT_TRUE(episode.terminated) << "seed " << seed;
    EXPECT_LT(episode.length(), 300u) << "seed " << seed;
    EXPECT_FALSE(hopper_healthy(task->simulation().data()));
    // The healthy reward is paid on the terminating step too (v4).
    EXPECT_DOUBLE_EQ(episode.rewards.back()[0], episode.features.back()[0] + 1.0);
    total_length += episode.length();
    const std::vector<double> g = discounted_return(episode);
    for (int i = 0; i < 2; ++i) mean_return[i] += g[i] / episodes;
  }
  const double mean_length = total_length / episodes;
  const double hv = hypervolume_of_point(mean_return, task->info().hypervolume_reference);
  std::printf(
      "mo-hopper-2d-v4, zero action, %d seeds: mean length %.1f, mean discounted return "
      "(%.2f, %.2f), HV %.0f (reference: 148 steps, HV 25.1k)\n",
      episodes, mean_length, mean_return[0], mean_return[1], hv);
  EXPECT_NEAR(mean_length, 148.0, 15.0);
  EXPECT_NEAR(hv, 25100.0, 1500.0);
}

TEST(ControlFloor, ZeroActionHalfCheetahMatchesTheMeasuredFloor) {
  const std::unique_ptr<HalfCheetahTask> task = make_half_cheetah_task();
  const int episodes = 10;
  std::vector<double> mean_return(2, 0.0);
  for (int seed = 0; seed < episodes; ++seed) {
    const Episode episode = run_episode(*task, seed, zero_policy());
    ASSERT_FALSE(episode.terminated);
    ASSERT_EQ(episode.length(), 1000u);
    const std::vector<double> g = discounted_return(episode);
    EXPECT_EQ(g[1], 0.0);  // no control, no cost
    for (int i = 0; i < 2; ++i) mean_return[i] += g[i] / episodes;
  }
  const double hv = hypervolume_of_point(mean_return, task->info().hypervolume_reference);
  std::printf(
      "mo-halfcheetah-v4, zero action, %d seeds: mean discounted return (%.3f, %.3f), "
      "HV %.0f (reference: HV 10.0k)\n",
      episodes, mean_return[0], mean_return[1], hv);
  EXPECT_NEAR(hv, 10000.0, 200.0);
}

// Golden data from Gymnasium's own XMLs: hopper.xml and half_cheetah.xml (openai/gym's copies,
// global coordinates for the hopper) loaded in MuJoCo 2.2.2 on x86-64, started from the states
// these tasks' resets give for seeds 0, 1, ... and stepped with zero actions (frame_skip 4 and
// 5). models/*.xml reproduced them: the half-cheetah bit for bit, the hopper within 1e-14 (its
// frames are local here), with the same episode lengths. The hopper's length is chaotic in
// every parameter, so a change to the model almost surely changes some of them. Another
// MuJoCo build may round differently, hence the guard.
bool is_reference_mujoco_build() {
#if defined(__x86_64__)
  return mj_version() == 222;
#else
  return false;
#endif
}

TEST(ReferenceXml, ZeroActionHopperEpisodeLengthsMatchGymnasiumsXml) {
  if (!is_reference_mujoco_build()) GTEST_SKIP() << "golden data are from MuJoCo 2.2.2, x86-64";
  const std::size_t lengths[] = {123, 158, 139, 170, 149, 173, 165, 139, 197, 134,
                                 113, 191, 109, 162, 117, 241, 138, 179, 171, 151};
  const std::unique_ptr<HopperTask> task = make_hopper_task();
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    EXPECT_EQ(run_episode(*task, seed, zero_policy()).length(), lengths[seed]) << "seed " << seed;
  }
}

TEST(ReferenceXml, ZeroActionHalfCheetahDriftMatchesGymnasiumsXml) {
  if (!is_reference_mujoco_build()) GTEST_SKIP() << "golden data are from MuJoCo 2.2.2, x86-64";
  const double final_x[] = {0.04522496490487285, -0.072624894659700248, -0.016056931897021523,
                            -0.093802988311825833, -0.030850393195268486};
  const std::unique_ptr<HalfCheetahTask> task = make_half_cheetah_task();
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    run_episode(*task, seed, zero_policy());
    EXPECT_NEAR(task->simulation().data().qpos[0], final_x[seed], 1e-12) << "seed " << seed;
  }
}

// ----------------------------------------------------------------------------------------------
// Independence and repeatability.

TEST(Clone, SharesTheModelButNotTheState) {
  const std::unique_ptr<HopperTask> original = make_hopper_task();
  std::vector<double> obs(11), reward(2), features(1);
  original->reset(7, obs.data());
  const std::unique_ptr<Task> clone = original->clone();
  const auto* hopper_clone = dynamic_cast<const HopperTask*>(clone.get());
  ASSERT_NE(hopper_clone, nullptr);
  EXPECT_EQ(&hopper_clone->simulation().model(), &original->simulation().model());
  EXPECT_NE(&hopper_clone->simulation().data(), &original->simulation().data());
  EXPECT_EQ(clone->info().id, original->info().id);
  EXPECT_EQ(clone->info().action_low, original->info().action_low);

  // Interleaved: the clone's episode equals a fresh task's with the same seed and actions,
  // however the original is stepped and reset meanwhile.
  const std::unique_ptr<Task> fresh = make_task("mo-hopper-2d-v4");
  const Episode expected = run_episode(*fresh, 9, random_policy(1, 3));
  Episode interleaved;
  interleaved.reset_obs.resize(11);
  clone->reset(9, interleaved.reset_obs.data());
  const Policy clone_policy = random_policy(1, 3), other_policy = random_policy(2, 3);
  std::vector<double> action(3), clone_obs(11), clone_reward(2), clone_features(1);
  for (std::size_t t = 0; !interleaved.terminated; ++t) {
    other_policy(t, action.data());
    if (original->step(action.data(), obs.data(), reward.data(), features.data()).terminated) {
      original->reset(t, obs.data());
    }
    clone_policy(t, action.data());
    interleaved.terminated =
        clone->step(action.data(), clone_obs.data(), clone_reward.data(), clone_features.data())
            .terminated;
    interleaved.obs.push_back(clone_obs);
    interleaved.rewards.push_back(clone_reward);
    interleaved.features.push_back(clone_features);
  }
  EXPECT_TRUE(bitwise_equal(interleaved, expected));
}

TEST(Clone, OutlivesItsOriginal) {
  std::unique_ptr<Task> clone;
  {
    const std::unique_ptr<Task> original = make_task("mo-halfcheetah-v4");
    clone = original->clone();
  }
  const Episode episode = run_episode(*clone, 1, random_policy(3, 6), 100);
  EXPECT_EQ(episode.length(), 100u);
}

TEST(Repeat, SameSeedAndActionsGiveTheSameEpisodeBitForBit) {
  for (const std::string& id : task_ids()) {
    const std::unique_ptr<Task> task = make_task(id);
    const std::size_t action_dim = task->info().action_dim;
    const Episode first = run_episode(*task, 21, random_policy(5, action_dim));
    // The same task after other episodes, and a new task: mj_resetData leaves nothing behind.
    run_episode(*task, 22, random_policy(6, action_dim), 300);
    const Episode again = run_episode(*task, 21, random_policy(5, action_dim));
    const std::unique_ptr<Task> other = make_task(id);
    const Episode elsewhere = run_episode(*other, 21, random_policy(5, action_dim));
    EXPECT_TRUE(bitwise_equal(first, again)) << id;
    EXPECT_TRUE(bitwise_equal(first, elsewhere)) << id;
    // A different seed changes the episode.
    const Episode different = run_episode(*task, 23, random_policy(5, action_dim));
    EXPECT_FALSE(bitwise_equal(first, different)) << id;
  }
}

}  // namespace
}  // namespace mofb::mujoco
