; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-one-state-witness.smt2
; proof: beyond-thm-2 (claims: beyond-thm-2)
; step 02-one-state-witness: for eps_R >= (1-gamma) V_MAX: one self-looping state with reward (1-gamma) V_MAX in M and 0 in M_hat is a valid pair (reward error (1-gamma) V_MAX <= eps_R, transition error 0, values in [0, V_MAX]) with gap V_MAX = min(Eq. 4.13, V_MAX)
; lemmas: bellman_unique, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V Real) ; V(s) of the one-state witness
(declare-const V_MAX Real) ; value bound
(declare-const W Real) ; V_hat(s) of the one-state witness
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; L1 transition error
(declare-const gamma Real) ; discount
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R V_MAX) (> V_MAX 0.0))) ; [domain] 0 <= eps_R <= V_MAX
(assert (>= eps_R (* (- 1.0 gamma) V_MAX))) ; [premise: regime]
(assert (let ((a!1 (= V (+ (* (- 1.0 gamma) V_MAX) (* gamma V)))))
  (and a!1 (= W (+ 0.0 (* gamma W)))))) ; [lemma: bellman] one state, both models loop
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) V_MAX)) a!1)))
  (and (= (- V W) V_MAX)
       (= V V_MAX)
       (= W 0.0)
       (<= (* (- 1.0 gamma) V_MAX) eps_R)
       (>= (* (- 1.0 gamma) V_MAX) 0.0)
       (= (ite (<= a!2 V_MAX) a!2 V_MAX) V_MAX)))))
(assert (not goal))
(check-sat)
