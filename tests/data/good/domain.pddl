; A small rover domain using most of what the parser reads: a type hierarchy, either-types,
; constants, action costs from a static function, negative and equality preconditions,
; quantifiers, conditional effects. The bad files in ../bad/ are paired with it.
(define (domain rovers-lite)
  (:requirements :strips :typing :negative-preconditions :equality :action-costs
                 :conditional-effects :universal-preconditions :existential-preconditions
                 :disjunctive-preconditions)
  (:types place locatable - object
          rover sample - locatable
          base - place)
  (:constants home - base)
  (:predicates (at ?x - locatable ?p - place)
               (road ?from ?to - place)
               (carrying ?r - rover ?s - sample)
               (free ?r - rover)
               (marked ?x - (either place sample)))
  (:functions (total-cost) - number
              (distance ?from ?to - place) - number)
  (:action drive
    :parameters (?r - rover ?from ?to - place)
    :precondition (and (at ?r ?from) (road ?from ?to) (not (= ?from ?to)))
    :effect (and (not (at ?r ?from)) (at ?r ?to)
                 (increase (total-cost) (distance ?from ?to))))
  (:action pick
    :parameters (?r - rover ?s - sample ?p - place)
    :precondition (and (at ?r ?p) (at ?s ?p) (free ?r)
                       (or (marked ?s) (exists (?q - place) (and (road ?p ?q) (marked ?q)))))
    :effect (and (carrying ?r ?s) (not (free ?r)) (not (at ?s ?p)) (increase (total-cost) 1)))
  (:action unload
    :parameters (?r - rover)
    :precondition (and (at ?r home) (imply (free ?r) (forall (?s - sample) (not (carrying ?r ?s)))))
    :effect (and (free ?r)
                 (forall (?s - sample)
                   (when (carrying ?r ?s) (and (not (carrying ?r ?s)) (at ?s home))))))
)
