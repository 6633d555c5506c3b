; The clearance domain of octoclear: grasping a target object on a cluttered table, moving
; the objects that block it first. It follows the seed paper's action specification (Fig. 4):
; poses, trajectories and locations are *references* (symbols whose continuous values the
; TAMP interface finds with the motion planner later), and `obstacle`, `obstructs` and
; `isClearanceLocation` are facts that only the motion level can supply, learned on failure.
;
; Types: movable objects, grippers and arms; poses (base poses and arm/grasp poses share one
; type so that `isMotion` covers both arm and base motions, as in the paper); trajectories;
; locations on the table.
(define (domain clearance)
  (:requirements :strips :typing :negative-preconditions :universal-preconditions
                 :conditional-effects)
  (:types movable gripper arm pose traj location)
  (:predicates
    (isGrasp ?p - pose ?o - movable ?l - location)          ; ?p grasps ?o standing at ?l
    (isPlacementLocation ?l - location ?o - movable)        ; ?o may be put down at ?l
    (isClearanceLocation ?l - location ?obs - movable ?tar - movable) ; at ?l, ?obs no longer blocks ?tar
    (isMotion ?t - traj ?p1 - pose ?p2 - pose)              ; ?t takes the robot from ?p1 to ?p2
    (obstructs ?o2 - movable ?t - traj ?o - movable)        ; ?o2 blocks ?t, the path to ?o
    (obstacle ?o - movable)
    (robotAt ?p - pose)
    (objectAt ?o - movable ?l - location)
    (graspedBy ?o - movable ?g - gripper)
    (empty ?g - gripper)
    (hasGripper ?a - arm ?g - gripper)                      ; ?g is the gripper of arm ?a
    (inGoalRegion ?l - location))

  ; PickUp_PR2: the path to ?obj must be obstructed by no object. Once held, ?obj obstructs
  ; nothing any more.
  (:action PickUp
    :parameters (?obj - movable ?arm - arm ?gripper - gripper ?pose1 - pose ?pose2 - pose
                 ?traj - traj ?loc - location)
    :precondition (and (hasGripper ?arm ?gripper) (empty ?gripper) (robotAt ?pose1)
                       (objectAt ?obj ?loc) (isGrasp ?pose2 ?obj ?loc)
                       (isMotion ?traj ?pose1 ?pose2)
                       (forall (?o - movable) (not (obstructs ?o ?traj ?obj))))
    :effect (and (graspedBy ?obj ?gripper) (not (empty ?gripper)) (not (objectAt ?obj ?loc))
                 (forall (?o - movable ?t - traj) (not (obstructs ?obj ?t ?o)))))

  ; PutDownGeneral_PR2: put a non-obstacle down at a placement location.
  (:action PutDownGeneral
    :parameters (?obj - movable ?arm - arm ?gripper - gripper ?pose1 - pose ?pose2 - pose
                 ?traj - traj ?loc - location)
    :precondition (and (hasGripper ?arm ?gripper) (graspedBy ?obj ?gripper) (robotAt ?pose1)
                       (not (obstacle ?obj))
                       (isPlacementLocation ?loc ?obj) (isGrasp ?pose2 ?obj ?loc)
                       (isMotion ?traj ?pose1 ?pose2)
                       (forall (?o - movable) (not (obstructs ?o ?traj ?obj))))
    :effect (and (not (graspedBy ?obj ?gripper)) (empty ?gripper) (objectAt ?obj ?loc)))

  ; PutDownForClearance_PR2: put obstacle ?obs, which blocks ?tar, down where it blocks ?tar
  ; no more; that clearance location is used up.
  (:action PutDownForClearance
    :parameters (?obs - movable ?tar - movable ?arm - arm ?gripper - gripper ?pose1 - pose
                 ?pose2 - pose ?traj - traj ?loc - location)
    :precondition (and (hasGripper ?arm ?gripper) (graspedBy ?obs ?gripper) (robotAt ?pose1)
                       (obstacle ?obs)
                       (isClearanceLocation ?loc ?obs ?tar) (isGrasp ?pose2 ?obs ?loc)
                       (isMotion ?traj ?pose1 ?pose2)
                       (forall (?o - movable) (not (obstructs ?o ?traj ?obs))))
    :effect (and (not (graspedBy ?obs ?gripper)) (empty ?gripper) (objectAt ?obs ?loc)
                 (not (obstacle ?obs)) (not (isClearanceLocation ?loc ?obs ?tar))))

  ; MoveBase_PR2: move the mobile base.
  (:action MoveBase
    :parameters (?pose1 - pose ?pose2 - pose ?traj - traj)
    :precondition (and (robotAt ?pose1) (isMotion ?traj ?pose1 ?pose2))
    :effect (and (not (robotAt ?pose1)) (robotAt ?pose2))))
