; Exogenous events of the IPC logistics domain (../shared/benchmarks/logistics00/domain.pddl,
; not ours to ship), for its failure model (failures.json; docs/failure-models.md). An
; events file holds only :requirements and :action sections; the predicates are the
; domain's.
(define (domain logistics-failure-events)
  (:requirements :strips :equality :negative-preconditions)

  ; A package falls out of its truck where the truck stands.
  (:action drop-package
    :parameters (?p ?t ?l)
    :precondition (and (package ?p) (truck ?t) (location ?l) (in ?p ?t) (at ?t ?l))
    :effect (and (not (in ?p ?t)) (at ?p ?l)))

  ; A truck with a package is sent to another place of its city by mistake and the package
  ; is unloaded there: the truck's and the package's variables change at once.
  (:action misroute
    :parameters (?t ?p ?from ?to ?c)
    :precondition (and (truck ?t) (package ?p) (location ?to) (city ?c) (in ?p ?t)
                       (at ?t ?from) (in-city ?from ?c) (in-city ?to ?c) (not (= ?from ?to)))
    :effect (and (not (at ?t ?from)) (at ?t ?to) (not (in ?p ?t)) (at ?p ?to))))
