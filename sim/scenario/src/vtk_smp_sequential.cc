// Selects VTK's sequential SMP backend. A translation unit of its own, compiled as C++17: the
// VTK 9.1 vtkSMPTools.h header does not compile as C++20 (template-id constructors).
#include "vtk_smp_sequential.h"

#include <vtkSMPTools.h>

namespace rope::sim::detail {

bool useSequentialVtkSmp() { return vtkSMPTools::SetBackend("Sequential"); }

}  // namespace rope::sim::detail
