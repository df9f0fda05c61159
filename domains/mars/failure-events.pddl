; Exogenous events of the Mars domain that are not actions of the domain itself, for its
; failure model (failures.json; the format: docs/failure-models.md). The storm's
; `block-path` and the lander's `relocate` are actions of domain.pddl: the model names them
; as events. An events file holds only :requirements and :action sections; the types and
; predicates are the domain's.
(define (domain mars-failure-events)
  (:requirements :strips :typing)

  ; A gust blows a rover along a path to the waypoint at its other end.
  (:action gust
    :parameters (?r - rover ?from - waypoint ?to - waypoint)
    :precondition (and (at ?r ?from) (path ?from ?to))
    :effect (and (not (at ?r ?from)) (at ?r ?to))))
