; Exogenous events of the IPC satellite domain (../shared/benchmarks/satellite/domain.pddl,
; not ours to ship), for its failure model (failures.json; docs/failure-models.md). An
; events file holds only :requirements and :action sections; the predicates are the
; domain's.
(define (domain satellite-failure-events)
  (:requirements :strips :equality :negative-preconditions)

  ; A satellite drifts: it points to another direction.
  (:action drift
    :parameters (?s ?d ?d2)
    :precondition (and (satellite ?s) (direction ?d2) (pointing ?s ?d) (not (= ?d ?d2)))
    :effect (and (not (pointing ?s ?d)) (pointing ?s ?d2)))

  ; An instrument loses its calibration.
  (:action decalibrate
    :parameters (?i)
    :precondition (and (instrument ?i) (calibrated ?i))
    :effect (not (calibrated ?i)))

  ; An instrument shuts down; its satellite has power for another.
  (:action power-cut
    :parameters (?i ?s)
    :precondition (and (instrument ?i) (satellite ?s) (on_board ?i ?s) (power_on ?i))
    :effect (and (not (power_on ?i)) (not (calibrated ?i)) (power_avail ?s))))
