#include "model_loading.h"

#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace mofb::mujoco {
namespace {

// mjVFS holds fixed arrays for 2000 file names (about 2 MB), too big for the stack. The
// deleter frees the buffers mj_makeEmptyFileVFS allocated.
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};
using VfsPtr = std::unique_ptr<mjVFS, VfsDeleter>;

VfsPtr vfs_holding(const models::EmbeddedModel& model) {
  VfsPtr vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(model.mjcf.size());
  if (mj_makeEmptyFileVFS(vfs.get(), model.file_name, size) != 0) {
    throw std::runtime_error(std::string("MuJoCo's virtual file system refused ") +
                             model.file_name);
  }
  const int index = mj_findFileVFS(vfs.get(), model.file_name);
  if (index < 0) {
    throw std::runtime_error(std::string("MuJoCo's virtual file system lost ") + model.file_name);
  }
  std::memcpy(vfs->filedata[index], model.mjcf.data(), model.mjcf.size());
  return vfs;
}

}  // namespace

std::shared_ptr<const mjModel> load_model(const models::EmbeddedModel& model) {
  VfsPtr vfs = vfs_holding(model);
  char error[1024] = "";
  mjModel* compiled = nullptr;
  {
    // MuJoCo keeps the last compiled model in a global (for mj_saveLastXML): tasks made on
    // several threads at once compile one at a time rather than rely on MuJoCo's own locking.
    static std::mutex compiler_mutex;
    std::lock_guard<std::mutex> lock(compiler_mutex);
    compiled = mj_loadXML(model.file_name, vfs.get(), error, sizeof error);
  }
  if (compiled == nullptr) {
    throw std::runtime_error(std::string("MuJoCo could not load ") + model.file_name + ": " +
                             error);
  }
  return std::shared_ptr<const mjModel>(compiled, mj_deleteModel);
}

}  // namespace mofb::mujoco
