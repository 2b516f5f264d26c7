; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 overlap-split-core.smt2
; proof: lemmas
; step overlap-split-core: Eq. 4.7 entrywise: |p_i - q_i| = p_i - q_i when 0 <= q_i <= p_i
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real)
(declare-const b Real)
(assert (and (>= b 0.0) (<= b a))) ; [premise: 0 <= q <= p]
(define-fun goal () Bool (= (ite (>= (- a b) 0.0) (- a b) (- (- a b))) (- a b)))
(assert (not goal))
(check-sat)
