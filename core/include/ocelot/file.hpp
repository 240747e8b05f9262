#pragma once
// Reading input files safely: only regular files, up to a size limit, with
// errors that name the file. Config files, URDF models and run files go
// through here, so that /dev/zero, a fifo or a huge file is refused at once
// instead of being read forever.
#include <cstddef>
#include <string>

namespace ocelot {

// 64 MiB: far above any config, URDF or trajectory a run writes (the iCub URDF
// is 0.1 MiB, a 10 s walk's trajectory.csv about 2 MiB).
constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

// The whole content of `path`. Throws Error naming `what` and the path when
// it does not exist, is not a regular file (directory, device, fifo, socket),
// is larger than `max_bytes`, or cannot be read.
std::string readInputFile(const std::string& path, const std::string& what,
                          std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace ocelot
