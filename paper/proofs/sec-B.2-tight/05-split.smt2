; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-split.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 05-split: line 7 (termwise): ||P^t - M^t||_1 = ||P^t||_1 - ||M^t||_1 = 1 - ||M^t||_1 (Eq. 4.7 and unit mass)
; lemmas: overlap_split, stochastic_mass, series_linear
; termwise: the goal holds for the generic term; lemma series_linear gives the sums: (= L3 L4)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error at every step
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const nPM Real) ; ||P^t_{s0} - M^t_{s0}||_1
(declare-const nPt Real) ; ||P^t_{s0}||_1
(assert (and (= nPM (- nPt nM)) (>= nM 0.0) (>= nPM 0.0))) ; [lemma: overlap_split]
(assert (= nPt 1.0)) ; [lemma: stochastic_mass] P^t_{s0} is a product of stochastic rows
(define-fun goal () Bool (= (+ nPM (* nM eps_R)) (+ (- 1.0 nM) (* nM eps_R))))
(assert (not goal))
(check-sat)
