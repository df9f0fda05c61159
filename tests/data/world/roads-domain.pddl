; An untyped road network with type predicates, as IPC STRIPS domains write them
; (driverlog-style): trucks drive along links, drivers board and leave, packages are
; loaded and unloaded. Written for mars's tests: the links are static, so a closed road
; is an observation the translator compiled away.
(define (domain roads)
  (:requirements :strips)
  (:predicates (location ?l) (truck ?t) (driver ?d) (package ?p)
               (link ?from ?to) (at ?x ?l) (in ?p ?t) (driving ?d ?t) (empty ?t))
  (:action board
    :parameters (?d ?t ?l)
    :precondition (and (driver ?d) (truck ?t) (location ?l) (at ?d ?l) (at ?t ?l) (empty ?t))
    :effect (and (not (at ?d ?l)) (driving ?d ?t) (not (empty ?t))))
  (:action leave
    :parameters (?d ?t ?l)
    :precondition (and (driver ?d) (truck ?t) (location ?l) (driving ?d ?t) (at ?t ?l))
    :effect (and (at ?d ?l) (not (driving ?d ?t)) (empty ?t)))
  (:action drive
    :parameters (?t ?from ?to ?d)
    :precondition (and (truck ?t) (driver ?d) (location ?from) (location ?to)
                       (at ?t ?from) (driving ?d ?t) (link ?from ?to))
    :effect (and (not (at ?t ?from)) (at ?t ?to)))
  (:action load
    :parameters (?p ?t ?l)
    :precondition (and (package ?p) (truck ?t) (location ?l) (at ?p ?l) (at ?t ?l))
    :effect (and (not (at ?p ?l)) (in ?p ?t)))
  (:action unload
    :parameters (?p ?t ?l)
    :precondition (and (package ?p) (truck ?t) (location ?l) (in ?p ?t) (at ?t ?l))
    :effect (and (not (in ?p ?t)) (at ?p ?l))))
