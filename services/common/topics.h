// btrl's DDS topic names (ROS 2 style, "rt/" prefix) and the QoS profile each uses
// (deploy/dds/btrl_profiles.xml). One place, so every process and the docs agree.
#pragma once

namespace btrl::dds::topics {

inline constexpr const char* kWorkerStatus = "rt/btrl/worker/status";         // status
inline constexpr const char* kAssign = "rt/btrl/assign";                       // control
inline constexpr const char* kActRequest = "rt/btrl/act/request";              // rpc
inline constexpr const char* kActReply = "rt/btrl/act/reply";                  // rpc
inline constexpr const char* kTransitions = "rt/btrl/transitions";             // stream
inline constexpr const char* kEpisodeSummary = "rt/btrl/episode/summary";      // control
inline constexpr const char* kLearnerStatus = "rt/btrl/learner/status";        // status
inline constexpr const char* kPlacement = "rt/btrl/learner/placement";         // control
inline constexpr const char* kCheckpointUp = "rt/btrl/checkpoint/up";          // bulk
inline constexpr const char* kCheckpointDown = "rt/btrl/checkpoint/down";      // bulk
inline constexpr const char* kWeights = "rt/btrl/weights";                     // weights
inline constexpr const char* kSweepRequest = "rt/btrl/sweep/request";          // control
inline constexpr const char* kSweepReply = "rt/btrl/sweep/reply";              // control
inline constexpr const char* kSweepStatus = "rt/btrl/sweep/status";            // status

// The SweepStatus lists' bounds (idl/dds/btrl.idl): the scheduler lists at most this many learners'
// slots and workers; a learner or worker missing from a full list cannot tell it is not heard.
inline constexpr size_t kStatusMaxSlots = 256;
inline constexpr size_t kStatusMaxWorkers = 1024;

// Bytes of payload per CheckpointChunk (the IDL bound).
inline constexpr size_t kChunkBytes = 262144;

}  // namespace btrl::dds::topics
