// Workgroup-wide sum and exclusive sum of one uint per invocation, for any subgroup size: each
// subgroup scans with subgroupInclusiveAdd, subgroup 0 then scans the per-subgroup totals in chunks
// of gl_SubgroupSize (lavapipe has 8 lanes and up to 128 subgroups, so one chunk is not enough).
// Needs GL_KHR_shader_subgroup_arithmetic and _ballot enabled, a workgroup size that is a multiple
// of the subgroup size (full subgroups), and every invocation of the workgroup calling it.
#ifndef CANOPY_WORKGROUP_SCAN_GLSL
#define CANOPY_WORKGROUP_SCAN_GLSL

// The invocation's position for data that must stay in order: subgroup-major, lanes within. Used
// instead of gl_LocalInvocationIndex, whose mapping onto subgroups Vulkan leaves open.
uint workgroupRank() { return gl_SubgroupID * gl_SubgroupSize + gl_SubgroupInvocationID; }

shared uint wgScanPartials[gl_WorkGroupSize.x]; // one per subgroup; sized for one-lane subgroups
shared uint wgScanTotal;

// Subgroup 0 turns wgScanPartials[0..gl_NumSubgroups) into its exclusive scan; returns the total.
void scanSubgroupPartials() {
    if (gl_SubgroupID == 0u) {
        uint carry = 0u;
        for (uint base = 0u; base < gl_NumSubgroups; base += gl_SubgroupSize) {
            uint i = base + gl_SubgroupInvocationID;
            uint p = i < gl_NumSubgroups ? wgScanPartials[i] : 0u;
            uint x = subgroupInclusiveAdd(p);
            if (i < gl_NumSubgroups) wgScanPartials[i] = carry + x - p;
            carry += subgroupAdd(p);
        }
        if (subgroupElect()) wgScanTotal = carry;
    }
}

// Exclusive prefix of `value` over the workgroup's invocations in workgroupRank() order.
uint workgroupExclusiveAdd(uint value, out uint total) {
    uint inclusive = subgroupInclusiveAdd(value);
    if (gl_SubgroupInvocationID == gl_SubgroupSize - 1u) wgScanPartials[gl_SubgroupID] = inclusive;
    barrier();
    scanSubgroupPartials();
    barrier();
    total = wgScanTotal;
    uint result = wgScanPartials[gl_SubgroupID] + inclusive - value;
    barrier(); // a second call must not overwrite the partials before everyone has read them
    return result;
}

uint workgroupAdd(uint value) {
    uint total;
    workgroupExclusiveAdd(value, total);
    return total;
}

#endif
