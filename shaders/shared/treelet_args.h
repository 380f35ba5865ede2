// Push constants and control blocks of the treelet traversal (shared by C++ and GLSL): the
// `queues` pass (tag -> sort -> flag -> scan -> work queues) and the `traverse_treelet` pass.
// The report's III.C/III.D and IV.C (seed/realtime-gpu-raytracing.md), after Aila & Karras,
// "Architecture Considerations for Tracing Incoherent Rays" (HPG 2010) for treelets and Afra &
// Szirmay-Kalos, "Stackless Multi-BVH Traversal for CPU, MIC and GPU Ray Tracing" (CGF 2013)
// for the bit trail.
#ifndef CANOPY_TREELET_ARGS_H
#define CANOPY_TREELET_ARGS_H
#include "gpu_layout.h"

#ifdef __cplusplus
namespace canopy::gpu {
#else
// Declared here, defined at the end (after the structs they hold).
layout(buffer_reference) buffer TraversalStateBuffer;
layout(buffer_reference) buffer WorkQueueBuffer;
layout(buffer_reference) buffer QueueControlBuffer;
layout(buffer_reference) buffer TreeletBuffer;
layout(buffer_reference) buffer TreeletNodeBuffer;
layout(buffer_reference) buffer TreeletLeafBuffer;
layout(buffer_reference) buffer TraversalCounterBuffer;
#endif

// Ray hash below the treelet id in the sort key (--ray-hash on): 2 bits per axis of the
// direction (unit vector, each component quantised over [-1, 1]) above 2 bits per axis of the
// origin (quantised over the scene bounds): 12 bits, direction bits most significant.
CANOPY_CONST uint kRayHashBits = 12u;

// One work queue: rays [start, start + count) of the sorted ray list visit `treelet`;
// count <= the traverse workgroup size. total: 16 bytes
struct WorkQueue {
    uint treelet; uint start; uint count; uint pad;
};

// The rounds' control block, on the GPU only (the host never reads it inside a frame):
// queues_round sets each round's list length and the grids of its passes from the last round's
// outcome, queues_write the traversal's indirect dispatch, traverse_treelet counts finished rays.
// total: 96 bytes
struct QueueControl {
    uint groupsX; uint groupsY; uint groupsZ;   // traverse's vkCmdDispatchIndirect arguments
    uint queueCount;
    uint live;         // rays not yet finished at the start of this round (sorted first)
    uint finished;     // rays that finished during this round's traversal (and the tails after it)
    uint rounds;       // rounds of this batch that had work
    uint outOfBounds;  // set where an index or count read from the GPU's buffers is out of range
    uint count;        // entries of this round's list (the tail's, in kRoundsTail)
    uint initial;      // rays of the batch (its first round's list)
    uint state;        // kRoundsActive, kRoundsTail or kRoundsDone
    uint tails;        // tail dispatches that had work
    uint rayGroups[3];  // queues.tag, .flags, .write: kWorkgroupSize threads per group over count
    uint tileGroups[3]; // the sort's histogram and scatter: one group per tile of count keys
    uint tailGroups[3]; // traverse.tail: one thread per entry of the tail's list
    uint cutShort;     // 1: the rounds recorded ran out before the batch reached its tail
    uint cursor;       // --treelet-persistent on: the next queue a persistent workgroup takes
    uint doneGroups;   // --treelet-fused-queues on: queues_build's workgroups finished this round
};

CANOPY_CONST uint kRoundsActive = 0u;
CANOPY_CONST uint kRoundsTail = 1u;
CANOPY_CONST uint kRoundsDone = 2u;
// In the round log: the trace's rounds ran out before its tail (the next frame records more).
CANOPY_CONST uint kRoundsCutShort = 0x80000000u;

// queues_round's steps (one thread): kRoundStart before a batch's first round, kRoundNext
// before each later round, kRoundTail before each tail dispatch, kRoundEnd after the batch.
CANOPY_CONST uint kRoundStart = 0u;
CANOPY_CONST uint kRoundNext = 1u;
CANOPY_CONST uint kRoundTail = 2u;
CANOPY_CONST uint kRoundEnd = 3u;

struct QueuesRoundArgs {
    CANOPY_REF(QueueControlBuffer) control;
    CANOPY_REF(UintBuffer) liveCount;          // kRoundStart: the ray stack's live slots (0: rayCount rays)
    CANOPY_REF(CounterBuffer) counters;        // kRoundEnd: the frame's error flags
    CANOPY_REF(UintBuffer) roundLog;           // kRoundEnd: roundLog[logIndex] = rounds (| kRoundsCutShort),
                                               // roundLog[0] += rounds + tails
    uint step;                                 // kRoundStart ... kRoundEnd
    uint rayCount;                             // kRoundStart without liveCount: the rays of the pass
    uint raysPerId;                            // kRoundStart with liveCount: rays per live slot
    uint batchOffset;                          // kRoundStart: the batch's first ray of the pass
    uint batch;                                // kRoundStart: rays per batch at most
    uint tailDivisor;                          // a batch of n rays goes to the tail at n / tailDivisor live (0: never)
    uint tileSize;                             // the sort's keys per tile
    uint logIndex;                             // kRoundEnd
};

// Traversal counters (compiled in only with STATS): warp occupancy as DESIGN.md defines it,
// over every subgroup: leaf visits executed / (busiest lane's leaf visits * lanes with a ray).
// total: 32 bytes
struct TraversalCounters {
    uint leafVisits;       // sum over lanes (executed)
    uint leafSlots;        // sum over subgroups of max lane visits * active lanes (possible)
    uint nodeVisits;       // internal nodes whose child boxes were tested
    uint treeletVisits;    // ray-treelet visits (one per ray per round)
    uint rounds;           // rounds with at least one queue (host-counted; here for the record)
    uint pooledPairs;      // --treelet-leaf-shuffle on: (ray, triangle) pairs intersected through the leaf pool
    uint pooledSlots;      // its lane slots (rounds * lanes): pooledPairs / pooledSlots is the pool's occupancy
    uint pad2;
};

// queues.tag: one thread per ray of the round's list (control.count). In the first round, every
// ray's state and hit are initialised (rays with tmax < tmin finish at once). Writes key =
// treelet << hashBits | hash, or doneTreelet << hashBits for a finished ray, and value = ray id.
struct QueuesTagArgs {
    CANOPY_REF(UintBuffer) rayList;            // last round's sorted ray ids (unused in round 0)
    CANOPY_REF(UintBuffer) liveIds;            // round 0: the ray stack's live slots (0: ray i is entry i)
    CANOPY_REF(TraversalStateBuffer) states;
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(HitBuffer) hits;
    CANOPY_REF(Uint64Buffer) keys;             // out
    CANOPY_REF(UintBuffer) values;             // out
    CANOPY_REF(LbvhHeaderBuffer) header;       // scene bounds for the origin hash
    CANOPY_REF(QueueControlBuffer) control;    // count: the list's length
    uint raysPerId;                            // round 0 with liveIds: rays per live slot
    uint firstRound;
    uint batchOffset;                          // round 0: entry i of the list is ray batchOffset + i
    uint pad;
    uint doneTreelet;                          // = treelet count: sorts after every treelet
    uint hashBits;                             // 0 or kRayHashBits
};

// queues.flags: flag[i] = 1 where sorted position i starts a work queue (the start of a treelet's
// run, or every queueSize-th ray within it); the first finished position lowers control.live.
struct QueuesFlagsArgs {
    CANOPY_REF(Uint64Buffer) keys;             // sorted
    CANOPY_REF(UintBuffer) flags;              // out
    CANOPY_REF(QueueControlBuffer) control;    // count: the list's length; live lowered here
    uint hashBits;
    uint queueSize;
    uint doneTreelet;
    uint pad;
};

// queues.write: after the exclusive scan of the flags, one WorkQueue per flag; the last position
// writes the queue count and the indirect dispatch arguments. queues.build (--treelet-fused-queues
// on) takes the same arguments but flags and queueIndex: flags, slots and queues in one dispatch.
struct QueuesWriteArgs {
    CANOPY_REF(Uint64Buffer) keys;             // sorted
    CANOPY_REF(UintBuffer) flags;
    CANOPY_REF(UintBuffer) queueIndex;         // exclusive scan of flags
    CANOPY_REF(WorkQueueBuffer) queues;        // out
    CANOPY_REF(QueueControlBuffer) control;    // count: the list's length
    uint hashBits;
    uint queueSize;
    uint doneTreelet;
    uint pad;
};

// traverse_treelet: one workgroup per work queue, the queue's treelet in shared memory, one ray
// per invocation; leaves the ray's state for the next round.
struct TraverseTreeletArgs {
    CANOPY_REF(WorkQueueBuffer) queues;
    CANOPY_REF(QueueControlBuffer) control;
    CANOPY_REF(UintBuffer) rayIds;             // sorted ray list of this round
    CANOPY_REF(TraversalStateBuffer) states;
    CANOPY_REF(RayBuffer) rays;
    CANOPY_REF(HitBuffer) hits;
    CANOPY_REF(TreeletBuffer) treelets;
    CANOPY_REF(TreeletNodeBuffer) nodes;
    CANOPY_REF(TreeletLeafBuffer) leaves;
    CANOPY_REF(UintBuffer) prims;
    CANOPY_REF(TriangleBuffer) triangles;
    CANOPY_REF(TraversalCounterBuffer) stats;  // only read with STATS
    CANOPY_REF(CounterBuffer) counters;        // error flags
    CANOPY_REF(SceneRefsBuffer) scene;         // with TRIANGLE_FLAGS: what the alpha test reads
    uint listCapacity;                         // entries the ray lists hold (TAIL: control.count are used)
    uint tailSteps;                            // TAIL: node steps after which a ray stops and waits
    uint treeletCount;                         // bounds checked before anything is written (on lavapipe
    uint rayCount;                             // a write past a buffer lands in the process's heap)
};

#ifdef __cplusplus
static_assert(sizeof(WorkQueue) == 16, "WorkQueue layout");
static_assert(sizeof(QueueControl) == 96, "QueueControl layout");
static_assert(sizeof(QueuesRoundArgs) == 64, "QueuesRoundArgs layout");
static_assert(sizeof(TraversalCounters) == 32, "TraversalCounters layout");
static_assert(sizeof(QueuesTagArgs) == 96, "QueuesTagArgs layout");
static_assert(sizeof(QueuesFlagsArgs) == 40, "QueuesFlagsArgs layout");
static_assert(sizeof(QueuesWriteArgs) == 56, "QueuesWriteArgs layout");
static_assert(sizeof(TraverseTreeletArgs) == 128, "TraverseTreeletArgs layout");
} // namespace canopy::gpu
#else
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TraversalStateBuffer { TraversalState v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer WorkQueueBuffer { WorkQueue v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer QueueControlBuffer { QueueControl c; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TreeletBuffer { Treelet v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TreeletNodeBuffer { TreeletNode v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TreeletLeafBuffer { TreeletLeaf v[]; };
layout(buffer_reference, scalar, buffer_reference_align = 4) buffer TraversalCounterBuffer { TraversalCounters c; };
#endif
#endif
