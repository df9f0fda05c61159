; Exogenous events of the IPC depot domain (../shared/benchmarks/depot/domain.pddl, not ours
; to ship), for its failure model (failures.json; docs/failure-models.md). An events file
; holds only :requirements and :action sections; the predicates are the domain's.
(define (domain depot-failure-events)
  (:requirements :strips :equality)

  ; A crate slips from the hoist lifting it onto a clear surface where the hoist stands:
  ; the hoist is free again, the crate on the wrong pile.
  (:action crate-slips
    :parameters (?h ?c ?s ?p)
    :precondition (and (hoist ?h) (crate ?c) (surface ?s) (place ?p) (lifting ?h ?c)
                       (at ?h ?p) (at ?s ?p) (clear ?s) (not (= ?c ?s)))
    :effect (and (not (lifting ?h ?c)) (available ?h) (on ?c ?s) (at ?c ?p) (clear ?c)
                 (not (clear ?s))))

  ; A crate falls off its truck onto a clear surface where the truck stands.
  (:action crate-falls-off
    :parameters (?c ?t ?s ?p)
    :precondition (and (crate ?c) (truck ?t) (surface ?s) (place ?p) (in ?c ?t) (at ?t ?p)
                       (at ?s ?p) (clear ?s) (not (= ?c ?s)))
    :effect (and (not (in ?c ?t)) (on ?c ?s) (at ?c ?p) (clear ?c) (not (clear ?s))))

  ; A truck is sent to the wrong place.
  (:action misroute
    :parameters (?t ?from ?to)
    :precondition (and (truck ?t) (place ?from) (place ?to) (at ?t ?from) (not (= ?from ?to)))
    :effect (and (not (at ?t ?from)) (at ?t ?to))))
