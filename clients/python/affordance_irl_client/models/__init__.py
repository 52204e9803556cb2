"""Contains all the data models used in inputs/outputs"""

from .action_advice_request import ActionAdviceRequest
from .action_advice_request_objects_type_1 import ActionAdviceRequestObjectsType1
from .action_advice_request_objects_type_1_additional_property import ActionAdviceRequestObjectsType1AdditionalProperty
from .action_advice_request_previous_action import ActionAdviceRequestPreviousAction
from .action_advice_request_units import ActionAdviceRequestUnits
from .action_advice_response import ActionAdviceResponse
from .action_advice_response_action_marginals import ActionAdviceResponseActionMarginals
from .action_advice_response_affordance_marginals import ActionAdviceResponseAffordanceMarginals
from .action_advice_response_affordance_marginals_additional_property import (
    ActionAdviceResponseAffordanceMarginalsAdditionalProperty,
)
from .action_advice_response_affordances import ActionAdviceResponseAffordances
from .action_advice_response_segment import ActionAdviceResponseSegment
from .action_advice_response_summary import ActionAdviceResponseSummary
from .action_advice_response_summary_additional_property import ActionAdviceResponseSummaryAdditionalProperty
from .advice_context import AdviceContext
from .boundaries import Boundaries
from .demo_object import DemoObject
from .demo_object_type import DemoObjectType
from .demonstration import Demonstration
from .demonstration_schema_schemas_demonstration_v1_json_get_response_demonstration_schema_schemas_demonstration_v1_json_get import (
    DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet,
)
from .demonstration_units import DemonstrationUnits
from .driver import Driver
from .episode import Episode
from .episode_step import EpisodeStep
from .field_error import FieldError
from .health import Health
from .intent_advice_of_model_advice_intent_get_level_type_0 import IntentAdviceOfModelAdviceIntentGetLevelType0
from .intent_advice_out import IntentAdviceOut
from .intent_advice_out_consistency_ratios import IntentAdviceOutConsistencyRatios
from .intent_advice_out_pairwise import IntentAdviceOutPairwise
from .intent_advice_out_priorities import IntentAdviceOutPriorities
from .intent_advice_out_priorities_additional_property import IntentAdviceOutPrioritiesAdditionalProperty
from .intent_advice_request import IntentAdviceRequest
from .intent_advice_request_weights import IntentAdviceRequestWeights
from .intent_advice_response import IntentAdviceResponse
from .intent_advice_response_levels import IntentAdviceResponseLevels
from .job_out import JobOut
from .job_out_error_type_0 import JobOutErrorType0
from .job_out_result_type_0 import JobOutResultType0
from .job_out_state import JobOutState
from .level_detail import LevelDetail
from .level_detail_training import LevelDetailTraining
from .level_detail_weights import LevelDetailWeights
from .level_detail_weights_additional_property import LevelDetailWeightsAdditionalProperty
from .metric_frame import MetricFrame
from .metric_frame_joints import MetricFrameJoints
from .metric_frame_objects import MetricFrameObjects
from .model_detail import ModelDetail
from .model_detail_levels import ModelDetailLevels
from .model_detail_training import ModelDetailTraining
from .model_list import ModelList
from .model_summary import ModelSummary
from .object_knowledge_out import ObjectKnowledgeOut
from .object_knowledge_out_parts import ObjectKnowledgeOutParts
from .object_summary_in import ObjectSummaryIn
from .object_summary_in_hand_end import ObjectSummaryInHandEnd
from .object_summary_in_hand_nearest import ObjectSummaryInHandNearest
from .object_summary_in_hand_start import ObjectSummaryInHandStart
from .object_summary_in_head_nearest import ObjectSummaryInHeadNearest
from .object_types import ObjectTypes
from .problem_details import ProblemDetails
from .ranked_intent import RankedIntent
from .ready import Ready
from .ready_checks import ReadyChecks
from .recognize_recognize_post_level_type_0 import RecognizeRecognizePostLevelType0
from .recognize_recognize_post_method_type_0 import RecognizeRecognizePostMethodType0
from .recognize_request import RecognizeRequest
from .recognize_request_level_type_0 import RecognizeRequestLevelType0
from .recognize_request_method_type_0 import RecognizeRequestMethodType0
from .recognize_response import RecognizeResponse
from .recognize_response_details import RecognizeResponseDetails
from .recognize_response_level import RecognizeResponseLevel
from .recognize_response_method import RecognizeResponseMethod
from .recognize_response_model_level import RecognizeResponseModelLevel
from .recognize_response_reward_weights_type_0 import RecognizeResponseRewardWeightsType0
from .relation_frame import RelationFrame
from .relation_frame_pairs import RelationFramePairs
from .relation_frame_pairs_additional_property import RelationFramePairsAdditionalProperty
from .reward_advice_request import RewardAdviceRequest
from .reward_advice_request_level_type_0 import RewardAdviceRequestLevelType0
from .reward_advice_response import RewardAdviceResponse
from .reward_advice_response_weights import RewardAdviceResponseWeights
from .reward_png_models_model_id_reward_png_get_level_type_0 import RewardPngModelsModelIdRewardPngGetLevelType0
from .sample_list import SampleList
from .sample_summary import SampleSummary
from .sample_summary_levels_item import SampleSummaryLevelsItem
from .segment import Segment
from .segment_action import SegmentAction
from .segment_affordances import SegmentAffordances
from .segment_affordances_additional_property import SegmentAffordancesAdditionalProperty
from .segment_summary_in import SegmentSummaryIn
from .segment_summary_in_objects import SegmentSummaryInObjects
from .span import Span
from .state_advice_response import StateAdviceResponse
from .state_advice_response_units import StateAdviceResponseUnits
from .state_request import StateRequest
from .state_request_objects_type_1 import StateRequestObjectsType1
from .state_request_objects_type_1_additional_property import StateRequestObjectsType1AdditionalProperty
from .state_request_units import StateRequestUnits
from .state_response import StateResponse
from .step_out import StepOut
from .step_out_action_marginals_type_0 import StepOutActionMarginalsType0
from .step_out_affordance_marginals_type_0 import StepOutAffordanceMarginalsType0
from .step_out_affordance_marginals_type_0_additional_property import StepOutAffordanceMarginalsType0AdditionalProperty
from .step_out_affordances import StepOutAffordances
from .step_out_source import StepOutSource
from .step_out_summary_type_0 import StepOutSummaryType0
from .step_out_summary_type_0_additional_property import StepOutSummaryType0AdditionalProperty
from .stored_info import StoredInfo
from .stream_chunk import StreamChunk
from .stream_open_request import StreamOpenRequest
from .stream_open_request_level import StreamOpenRequestLevel
from .stream_open_request_method_type_0 import StreamOpenRequestMethodType0
from .stream_open_request_objects_type_1 import StreamOpenRequestObjectsType1
from .stream_open_request_objects_type_1_additional_property import StreamOpenRequestObjectsType1AdditionalProperty
from .stream_open_request_units import StreamOpenRequestUnits
from .stream_out import StreamOut
from .stream_out_level import StreamOutLevel
from .stream_out_method import StreamOutMethod
from .stream_out_units import StreamOutUnits
from .timing import Timing
from .train_request import TrainRequest
from .train_request_levels_type_0_item import TrainRequestLevelsType0Item
from .train_request_method import TrainRequestMethod
from .train_request_world import TrainRequestWorld
from .trajectory_out import TrajectoryOut
from .trajectory_out_level import TrajectoryOutLevel
from .trajectory_out_objects import TrajectoryOutObjects
from .world_list import WorldList
from .world_out import WorldOut
from .world_out_action_aliases import WorldOutActionAliases
from .world_out_affordance_aliases import WorldOutAffordanceAliases

__all__ = (
    "ActionAdviceRequest",
    "ActionAdviceRequestObjectsType1",
    "ActionAdviceRequestObjectsType1AdditionalProperty",
    "ActionAdviceRequestPreviousAction",
    "ActionAdviceRequestUnits",
    "ActionAdviceResponse",
    "ActionAdviceResponseActionMarginals",
    "ActionAdviceResponseAffordanceMarginals",
    "ActionAdviceResponseAffordanceMarginalsAdditionalProperty",
    "ActionAdviceResponseAffordances",
    "ActionAdviceResponseSegment",
    "ActionAdviceResponseSummary",
    "ActionAdviceResponseSummaryAdditionalProperty",
    "AdviceContext",
    "Boundaries",
    "Demonstration",
    "DemonstrationSchemaSchemasDemonstrationV1JsonGetResponseDemonstrationSchemaSchemasDemonstrationV1JsonGet",
    "DemonstrationUnits",
    "DemoObject",
    "DemoObjectType",
    "Driver",
    "Episode",
    "EpisodeStep",
    "FieldError",
    "Health",
    "IntentAdviceOfModelAdviceIntentGetLevelType0",
    "IntentAdviceOut",
    "IntentAdviceOutConsistencyRatios",
    "IntentAdviceOutPairwise",
    "IntentAdviceOutPriorities",
    "IntentAdviceOutPrioritiesAdditionalProperty",
    "IntentAdviceRequest",
    "IntentAdviceRequestWeights",
    "IntentAdviceResponse",
    "IntentAdviceResponseLevels",
    "JobOut",
    "JobOutErrorType0",
    "JobOutResultType0",
    "JobOutState",
    "LevelDetail",
    "LevelDetailTraining",
    "LevelDetailWeights",
    "LevelDetailWeightsAdditionalProperty",
    "MetricFrame",
    "MetricFrameJoints",
    "MetricFrameObjects",
    "ModelDetail",
    "ModelDetailLevels",
    "ModelDetailTraining",
    "ModelList",
    "ModelSummary",
    "ObjectKnowledgeOut",
    "ObjectKnowledgeOutParts",
    "ObjectSummaryIn",
    "ObjectSummaryInHandEnd",
    "ObjectSummaryInHandNearest",
    "ObjectSummaryInHandStart",
    "ObjectSummaryInHeadNearest",
    "ObjectTypes",
    "ProblemDetails",
    "RankedIntent",
    "Ready",
    "ReadyChecks",
    "RecognizeRecognizePostLevelType0",
    "RecognizeRecognizePostMethodType0",
    "RecognizeRequest",
    "RecognizeRequestLevelType0",
    "RecognizeRequestMethodType0",
    "RecognizeResponse",
    "RecognizeResponseDetails",
    "RecognizeResponseLevel",
    "RecognizeResponseMethod",
    "RecognizeResponseModelLevel",
    "RecognizeResponseRewardWeightsType0",
    "RelationFrame",
    "RelationFramePairs",
    "RelationFramePairsAdditionalProperty",
    "RewardAdviceRequest",
    "RewardAdviceRequestLevelType0",
    "RewardAdviceResponse",
    "RewardAdviceResponseWeights",
    "RewardPngModelsModelIdRewardPngGetLevelType0",
    "SampleList",
    "SampleSummary",
    "SampleSummaryLevelsItem",
    "Segment",
    "SegmentAction",
    "SegmentAffordances",
    "SegmentAffordancesAdditionalProperty",
    "SegmentSummaryIn",
    "SegmentSummaryInObjects",
    "Span",
    "StateAdviceResponse",
    "StateAdviceResponseUnits",
    "StateRequest",
    "StateRequestObjectsType1",
    "StateRequestObjectsType1AdditionalProperty",
    "StateRequestUnits",
    "StateResponse",
    "StepOut",
    "StepOutActionMarginalsType0",
    "StepOutAffordanceMarginalsType0",
    "StepOutAffordanceMarginalsType0AdditionalProperty",
    "StepOutAffordances",
    "StepOutSource",
    "StepOutSummaryType0",
    "StepOutSummaryType0AdditionalProperty",
    "StoredInfo",
    "StreamChunk",
    "StreamOpenRequest",
    "StreamOpenRequestLevel",
    "StreamOpenRequestMethodType0",
    "StreamOpenRequestObjectsType1",
    "StreamOpenRequestObjectsType1AdditionalProperty",
    "StreamOpenRequestUnits",
    "StreamOut",
    "StreamOutLevel",
    "StreamOutMethod",
    "StreamOutUnits",
    "Timing",
    "TrainRequest",
    "TrainRequestLevelsType0Item",
    "TrainRequestMethod",
    "TrainRequestWorld",
    "TrajectoryOut",
    "TrajectoryOutLevel",
    "TrajectoryOutObjects",
    "WorldList",
    "WorldOut",
    "WorldOutActionAliases",
    "WorldOutAffordanceAliases",
)
