#pragma once

namespace rope::sim::detail {

// Makes VTK's SMP tools run sequentially; returns whether the backend exists.
bool useSequentialVtkSmp();

}  // namespace rope::sim::detail
