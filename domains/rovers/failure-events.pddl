; Exogenous events of the IPC rovers domain (../shared/benchmarks/rovers/domain.pddl, not
; ours to ship), for its failure model (failures.json; docs/failure-models.md). An events
; file holds only :requirements and :action sections; the types and predicates are the
; domain's.
(define (domain rover-failure-events)
  (:requirements :typing)

  ; A dust storm closes a traverse for a rover: the paper's own failure on this domain
  ; (the translator compiles can_traverse away as static; T' keeps the ones the plan and
  ; the events need as variables).
  (:action close-traverse
    :parameters (?r - rover ?x - waypoint ?y - waypoint)
    :precondition (can_traverse ?r ?x ?y)
    :effect (not (can_traverse ?r ?x ?y)))

  ; A gust blows a rover along a traverse, and fills its empty store with dust: two
  ; variables change at once.
  (:action blow-rover
    :parameters (?r - rover ?s - store ?x - waypoint ?y - waypoint)
    :precondition (and (at ?r ?x) (can_traverse ?r ?x ?y) (store_of ?s ?r) (empty ?s))
    :effect (and (not (at ?r ?x)) (at ?r ?y) (not (empty ?s)) (full ?s)))

  ; A camera loses its calibration.
  (:action lose-calibration
    :parameters (?c - camera ?r - rover)
    :precondition (calibrated ?c ?r)
    :effect (not (calibrated ?c ?r))))
