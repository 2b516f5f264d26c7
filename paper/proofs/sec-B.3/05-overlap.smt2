; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-overlap.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 05-overlap: third display (the analogue of Eq. 4.9): ||P_bar_s||_1 = gamma - L1/2 >= gamma - (|S| - 1) eps_T, both augmented rows having mass gamma
; lemmas: overlap_identity
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const L1 Real) ; ||P^o_s - P^o_hat_s||_1 over S + s_x
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(declare-const o Real) ; ||P_bar_s||_1 (augmented rows)
(assert (and (= (* 2.0 o) (- (+ gamma gamma) L1)) (>= o 0.0) (>= L1 0.0))) ; [lemma: overlap_identity] both rows have mass gamma
(assert (let ((a!1 (* (to_real (* 2 (- n 1))) eps_T)))
  (<= L1 a!1))) ; [step: 04-l1-over-augmented-row]
(define-fun goal () Bool (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (>= o a!1)))
(assert (not goal))
(check-sat)
