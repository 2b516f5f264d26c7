; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-split-eq-4.7.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 06-split-eq-4.7: second display, line 4 (termwise): ||P^t - M^t||_1 = ||P^t||_1 - ||M^t||_1 (Eq. 4.7, since 0 <= M^t <= P^t)
; lemmas: overlap_split, series_linear
; termwise: the goal holds for the generic term; lemma series_linear gives the sums: (= L6 L7)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const nPM Real) ; ||P^t_{s0} - M^t_{s0}||_1
(declare-const nPt Real) ; ||P^t_{s0}||_1
(declare-const w Real) ; gamma^t at the generic step t
(assert (and (= nPM (- nPt nM)) (>= nM 0.0) (>= nPM 0.0))) ; [lemma: overlap_split]
(define-fun goal () Bool (= (* w (+ nPM (* nM eps_R))) (+ (- (* w nPt) (* w nM)) (* (* w nM) eps_R))))
(assert (not goal))
(check-sat)
