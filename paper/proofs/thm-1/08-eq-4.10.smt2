; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 08-eq-4.10.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 08-eq-4.10: second display, line 6 (termwise): ||M^t_{s0}||_1 >= (1 - eps_T/2)^t (Eq. 4.10) and eps_R - 1 <= 0
; lemmas: power_range, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= L8 L9)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const q_t Real) ; (1 - eps_T/2)^t
(declare-const w Real) ; gamma^t at the generic step t
(assert (=> (and (>= gamma 0.0) (<= gamma 1.0)) (and (>= w 0.0) (<= w 1.0)))) ; [lemma: power_range] w = gamma^t lies in [0, 1]
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2 (an L1 distance)
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1 (rewards lie in [0, 1])
(assert (>= nM q_t)) ; [proof: eq-4.10/11-induction] Eq. 4.10 at step t
(define-fun goal () Bool (let ((a!1 (+ w (* (* w (- eps_R 1.0)) nM)))
      (a!2 (+ w (* (* w (- eps_R 1.0)) q_t))))
  (<= a!1 a!2)))
(assert (not goal))
(check-sat)
