// Common prologue of every compute shader (each .comp enables GL_GOOGLE_include_directive first):
// the buffer reference types (buffers.glsl), the workgroup size as specialization constant 0, and
// the linear thread index.
#include "buffers.glsl"

layout(local_size_x_id = 0) in;

// The dispatch folds grids beyond 65535 groups into Y (engine/core/compute_program.h).
uint threadIndex() {
    return (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x + gl_LocalInvocationID.x;
}
