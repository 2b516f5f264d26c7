; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 07-unit-mass.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 07-unit-mass: second display, line 5 (termwise): ||P^t_{s0}||_1 = 1 (a distribution)
; lemmas: stochastic_mass, series_linear
; termwise: the goal holds for the generic term; lemma series_linear gives the sums: (= L7 L8)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const nPt Real) ; ||P^t_{s0}||_1
(declare-const w Real) ; gamma^t at the generic step t
(assert (= nPt 1.0)) ; [lemma: stochastic_mass] P^t_{s0} is a row of a power of a stochastic matrix
(define-fun goal () Bool (= (+ (- (* w nPt) (* w nM)) (* (* w nM) eps_R)) (+ w (* w (- eps_R 1.0) nM))))
(assert (not goal))
(check-sat)
